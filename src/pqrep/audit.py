"""`pqrep audit`: trust a results/ folder without rerunning it, by checking
1. every artefact of the manifest against its sha256, and every file the
   manifest does not know;
2. every run's and ground truth's parameters against the config;
3. every metric of metrics.csv, recomputed from the cached snapshots;
4. summary.csv, recomputed from metrics.csv, and each variant's tables
   against the two;
5. (--rerun N, --run NAME) chosen runs, recomputed from scratch;
6. (--published DOCS) the docs' tables and figures against this tree, its
   artefacts against the published fingerprints, and the published record
   from its own files (audit_docs, which a clone without results/ runs
   alone): the shipped files against their fingerprints, the claims judged
   again, the article and the README rendered again from docs/results.
It only reads results/: recomputed runs go to a temporary folder.
"""
from __future__ import annotations

import json
import math
import os
import random
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pqrep import artefacts, layout
from pqrep.provenance import fingerprint, sha256
from pqrep.workflow import config, config_files, plan
from pqrep.workflow.runs import Run, truth_task

if TYPE_CHECKING:
    import pandas as pd

TOL = 1e-12
PROGRESS_EVERY = 250  # runs between progress lines
Progress = Callable[[str], None] | None  # told what the audit is doing, a line at a time
NOT_ARTEFACTS = (layout.MANIFEST, layout.REPORT)  # made outside the DAG's records
NOT_CHECKED = (f"{layout.BENCHMARKS}/",)  # Snakemake's benchmarks: times, which differ from run to run
# what a variant's settings alone make, the same whichever other families a config runs
VARIANT_MADE = (f"{layout.RESULTS}/runs/", f"{layout.RESULTS}/ground_truth/", f"{layout.RESULTS}/tables/variants/",
                f"{layout.FIGURES}/")


class Audit:
    """The findings: per check, what was checked and what failed."""

    def __init__(self):
        self.checks = []  # (name, n_checked, failures)

    def add(self, name: str, n: int, failures: list[str]) -> None:
        self.checks.append((name, n, failures))

    @property
    def ok(self) -> bool:
        return all(not f for _, _, f in self.checks)

    def report(self, most: int = 20) -> str:
        lines = [f"{'check':34s} {'checked':>8s}  result"]
        for name, n, failures in self.checks:
            lines.append(f"{name:34s} {n:8d}  {'ok' if not failures else f'{len(failures)} FAILED'}")
        for name, _, failures in self.checks:
            for f in failures[:most]:
                lines.append(f"  {name}: {f}")
            if len(failures) > most:
                lines.append(f"  {name}: ... and {len(failures) - most} more")
        lines.append("audit: all checks hold" if self.ok else "audit: FAILED")
        return "\n".join(lines)


def check_files(root: Path, manifest: dict, audit: Audit) -> None:
    failures = []
    known = manifest["artefacts"]
    for rel, entry in known.items():
        path = root / rel
        if not path.is_file():
            failures.append(f"{rel}: missing")
        elif sha256(path) != entry["sha256"]:
            failures.append(f"{rel}: sha256 differs from the manifest")
    audit.add("files vs manifest sha256", len(known), failures)
    # a file the manifest does not know was not changed, but left: by a family
    # or study taken out of the config, or put there by hand
    on_disk = sorted(str(p.relative_to(root)) for p in (root / layout.RESULTS).rglob("*") if p.is_file())
    unknown = [f"{rel}: not in the manifest (left by an earlier config? `pqrep prune` removes what the "
               "workflow no longer plans)" for rel in on_disk
               if rel not in known and rel not in NOT_ARTEFACTS and not rel.startswith(NOT_CHECKED)]
    audit.add("files the manifest does not know", len(on_disk), unknown)


def check_published(root: Path, docs: Path, audit: Audit) -> None:
    """This tree against what docs/ publishes: each published figure and table
    has the bytes of this tree's (tables without their CPU-time columns and
    rows; a figure drawn against CPU seconds is not compared)."""
    from pqrep import docs as published_docs
    from pqrep.provenance import TIMING_FIGURES
    results = root / layout.RESULTS
    article = (results / "docs" / "article.md")
    pairs = published_docs.published(results, docs, article.read_text() if article.is_file() else "")
    failures, compared = [], 0
    for made, shipped in pairs:
        if made.name.startswith(TIMING_FIGURES) and made.suffix == ".png":
            continue
        if not shipped.is_file() and not made.is_file():
            continue  # a study this tree and the docs both lack
        compared += 1
        if not shipped.is_file():
            failures.append(f"{shipped}: not published")
        elif not made.is_file():
            failures.append(f"{made.relative_to(root)}: missing from this tree")
        elif fingerprint(made) != fingerprint(shipped):
            failures.append(f"{made.relative_to(root)}: differs from the published {shipped}")
    audit.add("this tree vs the published docs", compared, failures)


def published_fingerprints(docs: Path, audit: Audit, name: str) -> dict[str, str] | None:
    """docs/results/fingerprints.csv (make docs): results/ path -> fingerprint."""
    from pqrep.docs import FINGERPRINTS
    try:
        rows = artefacts.load_csv(docs / "results" / FINGERPRINTS, ("path", "fingerprint"))
    except artefacts.ArtefactError as e:
        audit.add(name, 0, [str(e)])
        return None
    return dict(zip(rows.path, rows.fingerprint))


def check_fingerprints(root: Path, manifest: dict, docs: Path, audit: Audit) -> None:
    """This tree's artefacts against the fingerprints docs/ publishes: "my run
    reproduces the published bytes" (CPU times aside; an artefact of a study
    the docs do not run is not compared).  A tree of other config files than
    the published ones (`make replicate`'s) is compared on what its own
    settings alone make: runs, ground truths, each variant's tables, figures."""
    from pqrep.docs import SHIPPED, config_files
    name = "this tree vs published fingerprints"
    wanted = published_fingerprints(docs, audit, name)
    if wanted is None:
        return
    have = manifest["artefacts"]
    if config_files(manifest) != SHIPPED or manifest.get("config_overrides"):
        name += " (what a variant makes)"
        wanted = {p: f for p, f in wanted.items() if p in have and p.startswith(VARIANT_MADE)}
    failures = [f"{path}: missing from this tree" if path not in have else f"{path}: differs from its published fingerprint"
                for path, value in wanted.items() if have.get(path, {}).get("fingerprint") != value]
    audit.add(name, len(wanted), failures)


def check_published_files(docs: Path, audit: Audit) -> None:
    """Each table and figure docs/ ships against its published fingerprint:
    one changed byte is one line naming the file."""
    from pqrep.printing import flat
    name = "published files vs their fingerprints"
    wanted = published_fingerprints(docs, audit, name)
    if wanted is None:
        return
    shipped = {layout.table_path(p.name): p for p in (docs / "results").glob("*.csv")}
    shipped |= {p: docs / "figures" / flat(p) for p in wanted if p.startswith(f"{layout.FIGURES}/")}
    compared = {p: f for p, f in shipped.items() if p in wanted and f.is_file()}
    failures = [f"{f}: differs from the published fingerprint of {p}" for p, f in sorted(compared.items())
                if fingerprint(f) != wanted[p]]
    audit.add(name, len(compared), failures)


def check_rendered(docs: Path, readme: Path, the_plan: plan.Plan, audit: Audit) -> None:
    """The article, replication.md and the README's findings rendered again by
    the templates from docs/results (summary_cited.csv: the rows of
    summary.csv the prose cites) and compared with what docs/ and the README
    hold (the cost and the revision make docs writes in aside): every
    number of the prose comes from the published tables."""
    from pqrep import docs as published_docs
    from pqrep import writeup
    name = "prose rendered again from docs/results"
    folder = docs / "results"
    paths = [folder / ("summary_cited.csv" if Path(p).name == "summary.csv" else Path(p).name)
             for p in the_plan.written_tables()]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        audit.add(name, 0, [f"{missing[0]}: missing"])
        return
    tables = writeup.load_tables([str(p) for p in paths])
    tables["summary"] = tables.pop("summary_cited")
    figures = [f"{layout.FIGURES}/{p.name}" for p in sorted((docs / "figures").glob("*.png"))]
    ctx = writeup.context(tables, writeup.template_config(the_plan.cfg), figures)
    templates = config_files.CHECKOUT / "workflow" / "templates"
    made = {docs / "article.md": published_docs.with_cpu_figures(writeup.render(templates, "article.md", ctx)),
            docs / "replication.md": writeup.render(templates, "replication.md", ctx)}
    made = {path: published_docs.without_measured(text) for path, text in made.items()}
    shown = {path: published_docs.without_measured(path.read_text()) if path.is_file() else None for path in made}
    guide = readme.read_text() if readme.is_file() else ""
    blocks = [published_docs.between(guide), published_docs.between(guide, published_docs.FIGURES_START,
                                                                  published_docs.FIGURES_END)]
    shown[readme] = None if None in blocks else "".join(blocks)
    made[readme] = writeup.render(templates, "readme.md", ctx) + writeup.render(templates, "readme_figures.md", ctx)
    failures = [f"{path}: missing" if shown[path] is None else f"{path}: {_first_difference(text, shown[path])}"
                for path, text in made.items() if shown[path] != text]
    audit.add(name, len(made), failures)


def _first_difference(made, shown):
    for k, (a, b) in enumerate(zip(made.splitlines(), shown.splitlines()), 1):
        if a != b:
            at = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
            start = max(0, at - 20)
            return f"line {k} differs from the rendering: {b[start:at + 20]!r} where it gives {a[start:at + 20]!r}"
    return "differs in its length from the rendering"


def check_docs(docs: Path, readme: Path, the_plan: plan.Plan, audit: Audit) -> None:
    """What the repository publishes, from its own files: claims.csv judged
    again from the summary rows it was judged from (docs/results/claims_inputs.csv,
    with tasks_claims.csv and readings_summary.csv when the config runs
    them), and the README's verdicts and measured figures against it."""
    from pqrep import writeup
    from pqrep.judge import claims as paper_claims
    from pqrep.judge import tasks as task_judge
    from pqrep.measure import aggregate
    folder = docs / "results"
    try:
        inputs = artefacts.load_csv(folder / "claims_inputs.csv", aggregate.SUMMARY_COLUMNS)
        published = artefacts.load_csv(folder / "claims.csv", paper_claims.COLUMNS)
        tasks = artefacts.load_csv(folder / "tasks_claims.csv", task_judge.CLAIM_COLUMNS) if the_plan.task_variants else None
        readings = artefacts.load_csv(folder / "readings_summary.csv") if the_plan.reading_plan else None
    except artefacts.ArtefactError as e:
        audit.add("claims judged again from docs/results", 0, [str(e)])
        return
    again = paper_claims.table(inputs, the_plan.states, the_plan.claims, tasks, readings)
    text = again.to_csv(index=False, lineterminator="\n")
    def said(row):
        return tuple("" if x != x else str(x) for x in (row.verdict, row.measured))  # an empty cell as ""
    failures = [] if text == (folder / "claims.csv").read_text() else [
        f"{folder / 'claims.csv'}: claim {a.id} judged again from claims_inputs.csv: {', '.join(said(a))}"
        for a, b in zip(again.itertuples(), published.itertuples()) if said(a) != said(b)
    ] or [f"{folder / 'claims.csv'}: differs from the table judged again from claims_inputs.csv"]
    audit.add("claims judged again from docs/results", len(again), failures)
    rows = {}
    if not readme.is_file():
        audit.add("README's findings vs claims.csv", 0, [f"{readme}: missing"])
        return
    for line in readme.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) > 3 and cells[0].isdigit():
            rows[int(cells[0])] = (cells[2].strip("*"), cells[3])
    made = writeup.claims(published)
    failures = []
    for cid, c in made.items():
        verdict, measured = rows.get(cid, (None, None))
        # the standard tasks' claims show a count and link their table (docs/results/tasks.md)
        shown = measured if measured is None or "](docs/results/" not in measured else c["measured"]
        if (verdict, shown) != (c["verdict"], c["measured"]):
            failures.append(f"{readme}: claim {cid}: {verdict}, {measured} where claims.csv has "
                            f"{c['verdict']}, {c['measured']}")
    audit.add("README's findings vs claims.csv", len(made), failures)


def _diff(a, b, prefix=""):
    """Dotted keys where two JSON-like values differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            out += _diff(a.get(k), b.get(k), f"{prefix}{k}.")
        return out
    return [] if a == b else [f"{prefix[:-1]} is {a!r} in the run, {b!r} in the config"]


def _stale(root, path, wanted, keys=None):
    """Differences between the parameters a file carries and the config's
    (only `keys` of them when given: a ground truth also records its code hash)."""
    rel = path.relative_to(root)
    try:
        got = artefacts.read_params(path)
        if keys:
            got = {k: got.get(k) for k in keys}
        return [f"{rel}: stale: {d}" for d in _diff(got, wanted)]
    except artefacts.ArtefactError as e:
        return [str(e).replace(f"{root}/", "")]


def check_params(root: Path, the_plan: plan.Plan, audit: Audit) -> list[Run]:
    """Every ground truth and computed run against the config; returns the
    computed runs."""
    failures, n = [], 0
    for name in the_plan.truths:
        v = the_plan.variants[name]
        path = root / layout.truth_path(name)
        if path.is_file():
            n += 1
            failures += _stale(root, path, {"task": truth_task(v["task"]), "gamma": v["gamma"]}, keys=("task", "gamma"))
    expected = set(the_plan.computed)
    for run in sorted(expected):
        rel = run.path()
        if not (root / rel).is_file():
            failures.append(f"{rel}: missing (the config asks for it)")
            continue
        n += 1
        failures += _stale(root, root / rel, the_plan.run_spec(run))
    for p in sorted((root / layout.RUNS).glob("*/*/*/seed*.npz")):
        variant, regime, algo = p.parts[-4:-1]
        if Run(variant, regime, algo, int(p.stem[4:])) not in expected:
            failures.append(f"{p.relative_to(root)}: not asked for by the config")
    audit.add("parameters vs config", n, failures)
    return expected


def _close(a, b):
    if isinstance(a, float) and math.isnan(a) or isinstance(b, float) and math.isnan(b):
        return isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)
    return abs(float(a) - float(b)) <= TOL


def check_metrics(root: Path, the_plan: plan.Plan, audit: Audit, progress: Progress = None) -> pd.DataFrame:
    from pqrep.layout import RUN_KEYS, TRUTH_KEYS
    from pqrep.measure.aggregate import COUNTED, COUNTER_COLUMNS, LONG_COLUMNS
    from pqrep.measure.metrics import snapshot_metrics
    from pqrep.tasks.task import make_task
    from pqrep.workflow.stages.learn import return_table
    long = artefacts.load_csv(root / layout.table_path("metrics.csv"), LONG_COLUMNS)
    failures, n = [], 0
    truths, tasks = {}, {}
    groups = long.groupby(["variant", "regime", "algo", "seed"])
    for done, ((variant, regime, algo, seed), rows) in enumerate(groups, 1):
        if progress and (done % PROGRESS_EVERY == 0 or done == groups.ngroups):
            progress(f"metrics of {done:,} of {groups.ngroups:,} runs recomputed from their snapshots")
        # a run shared by several variants lies under the first one's name
        source = the_plan.source.get(Run(variant, regime, algo, int(seed)), Run(variant, regime, algo, int(seed)))
        rel = source.path()
        try:
            if source.variant not in truths:
                truths[source.variant] = artefacts.load_npz(root / the_plan.truth_path(source.variant), TRUTH_KEYS)
            run = artefacts.load_npz(root / rel, RUN_KEYS)
            spec = artefacts.read_params(root / rel)
        except artefacts.ArtefactError as e:
            failures.append(str(e).replace(str(root) + "/", ""))
            continue
        t = truths[source.variant]
        if source.variant not in tasks:
            tasks[source.variant] = make_task(**spec["task"])
        table = return_table(t, tasks[source.variant], spec["task"], spec["gamma"])
        every = snapshot_metrics(run["Q"], t["Q"], t["V"], t["terminal"], table)
        every.update({name: run[name].tolist() for name in COUNTED})
        k_of = {int(e): k for k, e in enumerate(run["episodes"])}
        ks = np.array([k_of.get(int(e), -1) for e in rows["episode"]])
        if (ks < 0).any():
            failures.append(f"metrics.csv: {rel}: rows at episode {int(rows['episode'].iloc[np.argmax(ks < 0)])}, "
                            "which the run has no snapshot of")
            continue
        for column in COUNTER_COLUMNS:
            differ = rows[column].to_numpy() != run[column][ks]
            if differ.any():
                episode = int(rows["episode"].iloc[np.argmax(differ)])
                failures.append(f"metrics.csv: {rel} episode {episode}: {column} differs from the run")
        for episode, metric, value, k in zip(rows["episode"].tolist(), rows["metric"].tolist(),
                                             rows["value"].tolist(), ks.tolist()):
            n += 1
            got = every[metric][k] if metric in every else None
            if got is None or not _close(value, got):
                failures.append(f"metrics.csv: {variant}/{regime}/{algo}/seed{seed} episode "
                                f"{episode} {metric} = {value!r}, recomputed {got!r}")
    audit.add("metrics.csv vs snapshots", n, failures)
    return long


def check_summary(root: Path, long: pd.DataFrame, the_plan: plan.Plan, audit: Audit) -> None:
    from pqrep.measure.aggregate import SUMMARY_COLUMNS, summary
    b = the_plan.cfg["bootstrap"]
    cached = artefacts.load_csv(root / layout.table_path("summary.csv"), SUMMARY_COLUMNS)
    fresh = summary(long, b["confidence"], b["resamples"], b["method"], b["seed"])
    keys = ["variant", "regime", "algo", "episode", "metric"]
    merged = cached.merge(fresh, on=keys, how="outer", suffixes=("", "_fresh"), indicator="side")
    failures = []
    for r in merged.to_dict("records"):
        where = f"summary.csv: {r['variant']}/{r['regime']}/{r['algo']} episode {r['episode']} {r['metric']}"
        if r["side"] != "both":
            failures.append(f"{where}: {'only in the file' if r['side'] == 'left_only' else 'missing'}")
            continue
        for col in ("n", "mean", "std", "ci_low", "ci_high"):
            if not _close(r[col], r[col + "_fresh"]):
                failures.append(f"{where}: {col} = {r[col]!r}, recomputed {r[col + '_fresh']!r}")
    audit.add("summary.csv vs metrics.csv", len(merged), failures)


def check_variant_tables(root: Path, the_plan: plan.Plan, audit: Audit) -> None:
    """Each variant's own tables, which its figures read, are its rows of
    metrics.csv and summary.csv: the two tables are theirs one after another."""
    from pqrep.measure.aggregate import LONG_COLUMNS, SUMMARY_COLUMNS
    from pqrep.workflow.stages.tables import joined_text
    failures = []
    for name, columns in (("metrics.csv", LONG_COLUMNS), ("summary.csv", SUMMARY_COLUMNS)):
        whole = root / layout.table_path(name)
        try:
            joined = joined_text([root / layout.table_path(f"variants/{v}/{name}") for v in the_plan.tabled], columns)
            if whole.read_text() != joined:
                failures.append(f"{layout.table_path(name)}: not the variants' tables one after another")
        except FileNotFoundError:
            failures.append(f"{layout.table_path(name)}: missing")
        except artefacts.ArtefactError as e:
            failures.append(str(e))
    audit.add("each variant's tables vs the whole", 2 * len(the_plan.tabled), failures)


def check_reruns(root: Path, the_plan: plan.Plan, expected: list[Run], n_random: int,
                 named: Sequence[str], seed: int, audit: Audit) -> None:
    from pqrep.workflow.stages.learn import learn
    chosen = [tuple(x.split("/")) for x in named]
    chosen = [Run(v, r, a, int(s.removeprefix("seed"))) for v, r, a, s in chosen]
    pool = sorted(set(expected) - set(chosen))
    chosen += random.Random(seed).sample(pool, min(n_random, len(pool)))
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        for run in chosen:
            rel = run.path()
            if run not in expected:
                failures.append(f"{rel}: not a run of the config")
                continue
            out = Path(tmp) / "run.npz"
            learn(root / the_plan.truth_path(run.variant), out, the_plan.run_spec(run), log=os.devnull)
            if fingerprint(out) != fingerprint(root / rel):
                failures.append(f"{rel}: rerun from scratch differs from the cached run")
    audit.add("runs recomputed from scratch", len(chosen), failures)


def run_audit(results: str | Path, config_path: str | Path | None = None, rerun: int = 0,
              runs: Sequence[str] = (), seed: int = 0, progress: Progress = None,
              published: str | Path | None = None) -> Audit:
    """Audit a results/ folder; returns an Audit (its .ok and .report()).
    `progress(line)` is told each check as it starts, and how far the
    metrics have come; `published` (a docs/ folder): also compare this tree's
    published figures and tables with those docs/ holds."""
    say = progress or (lambda line: None)
    results = Path(results).resolve()
    root = results.parent
    audit = Audit()
    manifest_path = root / layout.MANIFEST
    try:
        manifest = json.loads(manifest_path.read_text())
    except FileNotFoundError:
        raise artefacts.ArtefactError(f"{manifest_path}: missing (run the workflow first)") from None
    except ValueError:
        raise artefacts.ArtefactError(f"{manifest_path}: corrupt (not JSON)") from None
    if config_path:
        cfg = config.load(config.workflow_files([config_path] if isinstance(config_path, (str, Path)) else config_path))
    else:  # the files and --config values the run was given, read again
        cfg = config.load([config_files.from_checkout(f) for f in manifest["config_files"]],
                          manifest["config_overrides"])
    the_plan = plan.build(cfg)
    say(f"sha256 of {len(manifest['artefacts']):,} artefacts against the manifest")
    check_files(root, manifest, audit)
    say(f"parameters of {len(the_plan.truths):,} ground truths and {len(the_plan.computed):,} runs against the config")
    expected = check_params(root, the_plan, audit)
    long = check_metrics(root, the_plan, audit, say)
    say("summary.csv recomputed from metrics.csv")
    check_summary(root, long, the_plan, audit)
    check_variant_tables(root, the_plan, audit)
    if rerun or runs:
        say(f"{rerun + len(runs)} runs recomputed from scratch")
        check_reruns(root, the_plan, expected, rerun, runs, seed, audit)
    if published is not None:
        say(f"the figures, tables and fingerprints {published} publishes, against this tree, and its record "
            "from its own files")
        check_published(root, Path(published), audit)
        check_fingerprints(root, manifest, Path(published), audit)
        check_published_record(Path(published), the_plan, audit)
    return audit


def audit_docs(docs: str | Path) -> Audit:
    """A clone's published record alone, without a results/ tree (see
    check_published_record), under the config files `make all` runs
    (pqrep.docs.SHIPPED)."""
    from pqrep.docs import SHIPPED
    docs = Path(docs).resolve()
    cfg = config.load(config.workflow_files([config_files.from_checkout(f) for f in SHIPPED]))
    audit = Audit()
    check_published_record(docs, plan.build(cfg), audit)
    return audit


def check_published_record(docs: Path, the_plan: plan.Plan, audit: Audit) -> None:
    """docs/ and the README from their own files: the shipped files against
    their fingerprints, the claims judged again, the prose rendered again."""
    docs = docs.resolve()
    readme = docs.parent / "README.md"
    check_published_files(docs, audit)
    check_docs(docs, readme, the_plan, audit)
    check_rendered(docs, readme, the_plan, audit)
