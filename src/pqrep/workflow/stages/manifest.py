"""The manifest of every artefact (docs/method.md, "Artefacts")."""
from pathlib import Path

from pqrep import artefacts, provenance


def manifest(record_paths: list[str], truth_paths: list[str], out: str, about: dict, repo: str) -> None:
    """`about`: config_files and config_overrides (what --configfile and
    --config gave), config (validated); `repo`: the checkout (its git state)."""
    m = provenance.build_manifest(record_paths, truth_paths, repo, Path(repo) / "src" / "pqrep")
    artefacts.save_json(out, {k: about[k] for k in ("config_files", "config_overrides", "config")} | m)
