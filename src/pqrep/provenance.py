"""Provenance: what made each artefact, and the manifest of them all.

Every workflow job writes a provenance record (its rule, wildcards, parameters
and the fingerprints of its inputs) beside its outputs, under
results/provenance/ (pqrep.layout.provenance_path).  The manifest rule gathers
them into results/manifest.json
with each artefact's sha256, size and fingerprint, the package versions and the
code's git revision.

Two hashes per file: `sha256` of the bytes, and `fingerprint`, the sha256 of
its content without the CPU-time measurements (the `cpu_seconds` array of a
run, the cpu_* columns and the `cpu_seconds` rows of the tables), which are
the only things that differ between two runs of the same config.  The figures
drawn against CPU seconds (compute_*, scale_*) have no time-free content: their
fingerprint only names them.
"""
import hashlib
import json
import platform
import re
import subprocess
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from pqrep import artefacts, layout

TIMING = "cpu_seconds"
TIMING_PREFIX = "cpu_"  # the columns of CPU-time measurements (cpu_seconds, cpu_low, ...)
TIMING_FIGURES = ("compute_", "scale_")  # figures drawn against CPU seconds: no time-free content


def sha256(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


# sha256 of a file's bytes -> its fingerprint: the jobs of one process read the
# same tables, and the manifest takes every file's sha256 anyway.  Keyed by the
# bytes, not the file's stat: Snakemake touches every output after its job.
_FINGERPRINTS = {}


def fingerprint(path: str | Path, digest: str | None = None) -> str:
    """sha256 of the content without CPU-time measurements (see the module
    doc); `digest`, the file's sha256 when the caller has it."""
    key = digest or sha256(path)
    if key not in _FINGERPRINTS:
        _FINGERPRINTS[key] = _fingerprint(Path(path))
    return _FINGERPRINTS[key]


def cached_fingerprints() -> dict[str, str]:
    """The fingerprints this process has taken, by the sha256 of the files' bytes."""
    return dict(_FINGERPRINTS)


def remember_fingerprints(taken: dict[str, str]) -> None:
    """Fingerprints another process took (see cached_fingerprints)."""
    _FINGERPRINTS.update(taken)


def save_npz(path: str | Path, arrays: dict[str, np.ndarray]) -> None:
    """artefacts.save_npz, and the file's fingerprint taken from the arrays in memory:
    the next job of this process that reads it, and the manifest, need not
    decompress it again."""
    artefacts.save_npz(path, arrays)
    _FINGERPRINTS[sha256(path)] = _npz_fingerprint(arrays)


def _npz_fingerprint(arrays):
    h = hashlib.sha256()
    for name in sorted(arrays):
        if name != TIMING:
            a = np.ascontiguousarray(arrays[name])
            h.update(f"{name}:{a.dtype.str}:{a.shape}".encode())
            h.update(a.tobytes())
    return h.hexdigest()


def _fingerprint(path):
    if path.name.startswith(TIMING_FIGURES) and path.suffix in (".png", ".pdf"):
        return "drawn-against-cpu-seconds:" + path.name
    if path.suffix == ".npz":
        return _npz_fingerprint(artefacts.load_npz(path))
    if path.suffix == ".csv":
        lines = path.read_text().splitlines()
        header = lines[0].split(",") if lines else []
        if any(c.startswith(TIMING_PREFIX) for c in header) or "metric" in header:
            return hashlib.sha256(_csv_without_timing(lines, header).encode()).hexdigest()
    return sha256(path)


def _csv_without_timing(lines, header):
    """The table without its cpu_* columns and the rows of metric cpu_seconds."""
    drop = {i for i, c in enumerate(header) if c.startswith(TIMING_PREFIX)}
    metric = header.index("metric") if "metric" in header else None
    kept = []
    for line in lines:
        cells = line.split(",")
        if metric is not None and len(cells) > metric and cells[metric] == TIMING:
            continue
        kept.append(",".join(c for i, c in enumerate(cells) if i not in drop))
    return "\n".join(kept)


def _plain(x):
    """Snakemake's Namedlist and friends as plain JSON values."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (str, int, float, bool)) or x is None:
        return x
    return str(x)


def record(rule: str, wildcards: dict, params: dict, inputs: Iterable, outputs: Iterable) -> dict:
    """One job's provenance record."""
    return {"rule": rule, "wildcards": _plain(wildcards), "params": _plain(params),
            "inputs": {str(p): fingerprint(p) for p in inputs}, "outputs": [str(p) for p in outputs]}


def write_record(smk: object) -> None:
    """Called by a workflow script after its stage succeeded."""
    outputs = [p for p in smk.output if p != smk.output.prov]
    rec = record(smk.rule, dict(smk.wildcards.items()), dict(smk.params.items()),
                 list(smk.input), outputs)
    artefacts.save_json(smk.output.prov, rec)


def versions() -> dict[str, str]:
    """Python's version and that of every package pqrep depends on at run
    time, as installed (pyproject.toml's pinned `dependencies`, read back
    from pqrep's installed metadata: no second list to keep in step)."""
    from importlib.metadata import requires, version
    names = sorted({re.split(r"[\s;<>=!~\[]", req, maxsplit=1)[0]
                    for req in requires("pqrep") or () if "extra ==" not in req})
    return {"python": platform.python_version(), **{name: version(name) for name in names}}


def git_state(repo: str | Path) -> dict:
    def git(*args):
        p = subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True)
        return p.stdout.strip() if p.returncode == 0 else None
    rev = git("rev-parse", "HEAD")
    status = git("status", "--porcelain", "--untracked-files=no")
    return {"revision": rev, "dirty": bool(status) if status is not None else None}


def source_hash(src: str | Path) -> str:
    h = hashlib.sha256()
    for f in sorted(Path(src).rglob("*.py")) + sorted(Path(src).rglob("*.yaml")):
        h.update(str(f.relative_to(src)).encode() + b"\0" + f.read_bytes())
    return h.hexdigest()


def build_manifest(record_paths: Iterable[str | Path], truth_paths: Iterable[str | Path],
                   repo: str | Path, src: str | Path) -> dict:
    """The manifest of every artefact named by the provenance records, and of
    the ground truths (whose .npz holds their parameters).  Refuses records whose
    input fingerprints no longer match the files (stale DAG)."""
    entries = {}
    for path in sorted(truth_paths):
        params = artefacts.read_params(path)
        entries[path] = {"sha256": sha256(path), "size": Path(path).stat().st_size,
                           "fingerprint": fingerprint(path), "rule": "ground_truth",
                           "wildcards": {"variant": Path(path).stem}, "params": params,
                           "inputs": {}, "provenance": path}
    for rp in sorted(record_paths):
        rec = json.loads(Path(rp).read_text())
        for path, fp in rec["inputs"].items():
            if path.startswith(f"{layout.RESULTS}/") and fingerprint(path) != fp:
                raise artefacts.ArtefactError(f"{path}: changed after {rp} recorded it")
        for path in rec["outputs"] + [rp]:
            digest = sha256(path)
            entries[path] = {"sha256": digest, "size": Path(path).stat().st_size,
                               "fingerprint": fingerprint(path, digest), "rule": rec["rule"],
                               "wildcards": rec["wildcards"], "params": rec["params"],
                               "inputs": rec["inputs"], "provenance": rp}
    return {"versions": versions(), "git": git_state(repo), "source_sha256": source_hash(src),
            "artefacts": dict(sorted(entries.items()))}
