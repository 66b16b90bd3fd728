"""The `pqrep` console script.

    pqrep validate [CONFIG ...]        check what `snakemake --configfile CONFIG ...` runs:
                                       the variants and runs it makes
    pqrep audit [RESULTS] [--config CONFIG] [--rerun N] [--run VARIANT/REGIME/ALGO/seedK] [--published DOCS]
    pqrep docs [RESULTS] [--docs DOCS] [--readme README]
                                       copy what `make all` measured into docs/ and the README
    pqrep timed NAME -- COMMAND ...    run COMMAND and measure its cost (results/benchmarks/)
    pqrep prune [RESULTS] [--dry-run]  remove what the workflow no longer plans from results/

Bad input gets one line naming the field or file, and exit status 2; a failed
audit exits 1.
"""
import argparse
import sys

from pqrep.errors import Error
from pqrep.layout import RESULTS
from pqrep.workflow import config


def validate(args: argparse.Namespace) -> int:
    """What planning knows, and what a job would find out later: each learner
    file the config adds imports and defines its Learner; each ground truth
    the runs read passes its own check (solved here, `--no-truths` skips it)."""
    from pqrep.learners import registry
    from pqrep.workflow import plan
    the_plan = plan.build(config.load(config.workflow_files(args.config)))
    for algo in registry.algos():  # a file is imported once, for its first algo
        if not registry.shipped(algo):
            registry.check_imports(algo)
    if not args.no_truths:
        from pqrep.tasks.ground_truth import GroundTruthError, solve
        from pqrep.tasks.task import make_task
        for name in the_plan.truths:
            v = the_plan.variants[name]
            try:
                solve(make_task(**v["task"]), v["gamma"], v["ground_truth"]["require_positive"])
            except GroundTruthError as e:
                raise GroundTruthError(f"variant {name}: its ground truth: {e}") from None
    variants = the_plan.variants
    names = " + ".join(map(str, args.config)) or str(config.DEFAULT_FILE)
    print(f"{names}: valid; {len(variants)} variants ({', '.join(variants)}), {len(the_plan.runs)} runs, "
          f"{len(the_plan.computed)} computed (the others share their setting)"
          + ("" if args.no_truths else f"; {len(the_plan.truths)} ground truths solved"))
    return 0


def audit(args: argparse.Namespace) -> int:
    from pathlib import Path

    from pqrep.audit import audit_docs, run_audit
    from pqrep.layout import MANIFEST
    if args.published and not (Path(args.results).resolve().parent / MANIFEST).is_file():
        result = audit_docs(args.published)  # a clone without results/: its published record alone
        print(result.report())
        return 0 if result.ok else 1
    result = run_audit(args.results, args.config, args.rerun, args.run, args.seed,
                       progress=lambda line: print(f"pqrep audit: {line}", file=sys.stderr, flush=True),
                       published=args.published)
    print(result.report())
    return 0 if result.ok else 1


def docs(args: argparse.Namespace) -> int:
    from pqrep.docs import make_docs
    written = make_docs(args.results, args.docs, args.readme)
    print(f"pqrep docs: {len(written)} files from {args.results}")
    return 0


def timed(args: argparse.Namespace) -> int:
    from pathlib import Path

    from pqrep.timed import timed as run_timed
    command = args.command_line[1:] if args.command_line[:1] == ["--"] else args.command_line
    if not command:
        raise Error("timed: no command given (pqrep timed NAME -- COMMAND ...)")
    return run_timed(args.name, command, Path(args.templates))


def prune(args: argparse.Namespace) -> int:
    from pqrep.prune import prune as remove
    removed = remove(args.results, args.dry_run)
    verb = "would remove" if args.dry_run else "removed"
    for rel in removed:
        print(f"pqrep prune: {verb} {rel}")
    print(f"pqrep prune: {verb} {len(removed)} file{'s' * (len(removed) != 1)} the workflow no longer plans")
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="pqrep", description="PQ-learning replication tools")
    sub = p.add_subparsers(dest="command", required=True)
    v = sub.add_parser("validate", help="check a config file")
    v.add_argument("config", nargs="*", help="config files merged over config/config.yaml, "
                   "as --configfile merges them")
    v.add_argument("--no-truths", action="store_true", help="skip solving the ground truths (seconds each)")
    v.set_defaults(func=validate)
    a = sub.add_parser("audit", help="check a results/ folder from its cached outputs")
    a.add_argument("results", nargs="?", default=RESULTS)
    a.add_argument("--config", nargs="+", help="config files to compare with, merged over "
                   "config/config.yaml (default: the files and --config values the manifest names)")
    a.add_argument("--rerun", type=int, default=0, metavar="N", help="recompute N runs picked at random")
    a.add_argument("--run", action="append", default=[], metavar="VARIANT/REGIME/ALGO/seedK",
                   help="recompute this run (repeatable)")
    a.add_argument("--seed", type=int, default=0, help="seed of the random pick of --rerun")
    a.add_argument("--published", metavar="DOCS", help="also check that this tree reproduces the figures and "
                   "tables DOCS (the repository's docs/) publishes")
    a.set_defaults(func=audit)
    d = sub.add_parser("docs", help="copy the figures and tables the docs show from a results/ folder")
    d.add_argument("results", nargs="?", default=RESULTS)
    d.add_argument("--docs", default="docs")
    d.add_argument("--readme", default="README.md")
    d.set_defaults(func=docs)
    t = sub.add_parser("timed", help="run a command and measure its wall time, CPU, peak memory and disk")
    t.add_argument("name", help="the command's name in results/benchmarks/command_NAME.tsv")
    t.add_argument("command_line", nargs=argparse.REMAINDER, metavar="-- COMMAND ...")
    t.add_argument("--templates", default="workflow/templates")
    t.set_defaults(func=timed)
    r = sub.add_parser("prune", help="remove from a results/ folder what its config no longer plans")
    r.add_argument("results", nargs="?", default=RESULTS)
    r.add_argument("--dry-run", action="store_true", help="list them, remove nothing")
    r.set_defaults(func=prune)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except Error as e:  # the project's own: one line; any other keeps its traceback
        print(f"pqrep: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
