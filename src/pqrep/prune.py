"""`pqrep prune`: remove from results/ what the workflow no longer plans.

A family or study taken out of the config leaves its runs, tables and
figures behind; the audit then names them as files the manifest does not
know.  Snakemake itself knows which files its workflow uses
(`snakemake --list-untracked`), for the config files and `--config` values
the tree was made with (the manifest names them): what it lists under
results/ is removed, and said.  Snakemake's benchmark files and the report,
which are no job's outputs, stay.
"""
import json
import subprocess
import sys
from pathlib import Path

from pqrep import layout
from pqrep.artefacts import ArtefactError
from pqrep.workflow import config_files

KEPT = (f"{layout.BENCHMARKS}/", layout.REPORT)  # no job's outputs: never leftovers


def untracked(root: Path, manifest: dict) -> list[str]:
    """The files under results/ that the workflow, run with the manifest's
    config files and --config values, does not use."""
    snakemake = str(Path(sys.executable).parent / "snakemake")
    # the first is the workflow's default, which it reads unasked
    files = [str(config_files.from_checkout(f)) for f in manifest["config_files"][1:]]
    values = [f"{k}={json.dumps(v)}" for k, v in manifest.get("config_overrides", {}).items()]
    command = [snakemake, "-s", str(config_files.CHECKOUT / "Snakefile"), "--directory", str(root),
               "--list-untracked", *(["--configfile", *files] if files else []),
               *(["--config", *values] if values else [])]
    p = subprocess.run(command, capture_output=True, text=True)
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise ArtefactError(f"snakemake --list-untracked failed: {last}")
    return [line for line in p.stdout.splitlines()
            if line.startswith(f"{layout.RESULTS}/") and not line.startswith(KEPT)]


def prune(results: str | Path, dry_run: bool = False) -> list[str]:
    """Remove (dry_run: only list) the leftovers of results/; returns them."""
    root = Path(results).resolve().parent
    manifest_path = root / layout.MANIFEST
    try:
        manifest = json.loads(manifest_path.read_text())
    except FileNotFoundError:
        raise ArtefactError(f"{manifest_path}: missing (run the workflow first: it names the config)") from None
    except ValueError:
        raise ArtefactError(f"{manifest_path}: corrupt (not JSON)") from None
    leftovers = untracked(root, manifest)
    if not dry_run:
        for rel in leftovers:
            (root / rel).unlink()
        for folder in sorted({(root / rel).parent for rel in leftovers}, key=lambda p: -len(p.parts)):
            while folder != root / layout.RESULTS and folder.is_dir() and not any(folder.iterdir()):
                folder.rmdir()
                folder = folder.parent
    return leftovers
