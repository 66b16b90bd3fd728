"""`pqrep timed NAME -- COMMAND ...`: run one whole command (`make all`,
`make replicate`) and measure what it cost on this machine: wall time, CPU
time and peak memory of its processes (resource.getrusage of the children
waited for), and the disk of results/ after it.  Writes
results/benchmarks/command_NAME.tsv, then renders results/benchmarks/cost.md
from every command_*.tsv and the jobs' own Snakemake benchmark: files under
results/benchmarks/.  These figures change from run to run, so they live in
a file of their own (make docs copies it to docs/cost.md)."""
import math
import platform
import resource
import subprocess
import time
from pathlib import Path

import pandas as pd

from pqrep import artefacts, layout, writeup
from pqrep.artefacts import ArtefactError


def disk_mb(folder: Path) -> float:
    return sum(p.stat().st_size for p in Path(folder).rglob("*") if p.is_file()) / 2**20


def measure(name: str, command: list[str], root: Path = Path(".")) -> dict:
    """Run `command` and return its row of command_<name>.tsv."""
    t0 = time.perf_counter()
    try:
        code = subprocess.run(command).returncode
    except FileNotFoundError:
        raise ArtefactError(f"{command[0]}: no such command (pqrep timed NAME -- COMMAND ...)") from None
    wall = time.perf_counter() - t0
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return {"command": name, "wall_seconds": round(wall, 1), "cpu_seconds": round(usage.ru_utime + usage.ru_stime, 1),
            "max_rss_mb": round(usage.ru_maxrss / 1024, 1),  # Linux: kilobytes
            "results_mb": round(disk_mb(root / layout.RESULTS), 1), "exit": code}


def timed(name: str, command: list[str], templates: Path, root: Path = Path(".")) -> int:
    row = measure(name, command, root)
    if row["exit"] == 0:
        save_command_cost(root / layout.command_cost_path(name), row)
        render_cost(root, templates)
    return row["exit"]


def render_cost(root: Path, templates: Path) -> None:
    """results/benchmarks/cost.md from the commands' and the jobs' benchmark
    files, and the same figures as a paragraph of the article
    (cost_inline.md, which make docs puts there)."""
    benchmarks = root / layout.BENCHMARKS
    ctx = {**cost_context(benchmarks), "machine": machine()}
    (benchmarks / "cost.md").write_text(writeup.render(templates, "cost.md", ctx))
    (benchmarks / "cost_inline.md").write_text(writeup.render(templates, "cost_inline.md", ctx))


def machine() -> dict:
    import os
    return {"cores": os.cpu_count(), "processor": platform.processor() or platform.machine(),
            "system": f"{platform.system()} {platform.release()}", "python": platform.python_version()}


# --- the cost of a command, and of the jobs it ran -------------------------

COMMAND_COLUMNS = ("command", "wall_seconds", "cpu_seconds", "max_rss_mb", "results_mb", "exit")


def cost_context(benchmarks: Path) -> dict:
    """The commands' measured cost (command_<name>.tsv) and the jobs' own
    (Snakemake's benchmark: files, summed per rule)."""
    benchmarks = Path(benchmarks)
    commands = [pd.read_csv(p, sep="\t").iloc[0].to_dict() for p in sorted(benchmarks.glob("command_*.tsv"))]
    jobs = []
    for p in sorted(benchmarks.rglob("*.tsv")):
        if p.name.startswith("command_"):
            continue
        b = pd.read_csv(p, sep="\t")
        rule = p.relative_to(benchmarks).parts[0] if len(p.relative_to(benchmarks).parts) > 1 else p.stem
        jobs.append({"rule": rule, "s": float(b["s"].iloc[0]),
                     "max_rss": float(b["max_rss"].iloc[0]) if "max_rss" in b else math.nan})
    rules = {}
    for j in jobs:
        r = rules.setdefault(j["rule"], {"rule": j["rule"], "jobs": 0, "s": 0.0, "max_rss": 0.0})
        r["jobs"] += 1
        r["s"] += j["s"]
        if not math.isnan(j["max_rss"]):
            r["max_rss"] = max(r["max_rss"], j["max_rss"])
    return {"commands": commands, "rules": sorted(rules.values(), key=lambda r: -r["s"])}


def save_command_cost(path: Path, row: dict) -> None:
    artefacts.save_text(path, "\t".join(COMMAND_COLUMNS) + "\n" + "\t".join(str(row[c]) for c in COMMAND_COLUMNS)
                        + "\n")
