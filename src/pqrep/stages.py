"""The workflow's stages as plain functions of paths and parameters: the
rules' run: blocks, the audit script and the `pqrep` console script call
these.  Each reads only the artefacts of SPEC section 7 and writes its outputs
atomically."""
import functools
import json
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np

from pqrep import io, provenance
from pqrep.task import make_task

# Each stage imports what it alone needs (numba, pandas, scipy, matplotlib):
# a workflow job pays for its own imports only.

TRUTH_KEYS = ("next", "reward", "terminal", "starts", "coords", "outcome_next", "outcome_reward",
              "outcome_prob", "V", "Q", "policy")
RUN_KEYS = ("episodes", "Q", "steps", "backups", "decreases", "cpu_seconds", "memory_bytes")


def params_array(params):
    """A run's parameters as JSON in a 0-d string array: readable with allow_pickle=False."""
    return np.array(json.dumps(params, sort_keys=True))


def read_params(path):
    """The parameters an artefact (.npz) carries."""
    try:
        return json.loads(io.load_npz(path, ("params",))["params"].item())
    except ValueError:
        raise io.ArtefactError(f"{path}: its parameters are not JSON") from None


def ground_truth(out, task_params, gamma, require_positive, code):
    """The ground truth of a task; `code`, the hash of the code that made it,
    is kept with the task, gamma and the V* > 0 check in the .npz's params."""
    params = {"task": task_params, "gamma": gamma, "require_positive": require_positive, "code": code}
    task = make_task(**task_params)
    # the robot's start distribution changes no value: one solve for both
    same = {k: v for k, v in task_params.items() if k != "start"}
    truth = _solved(json.dumps([same, gamma, require_positive], sort_keys=True))
    provenance.save_npz(out, {**task_arrays(task), **truth, "params": params_array(params)})


def task_arrays(task):
    """The task's table as a ground truth file keeps it (a deterministic
    table's outcome arrays are empty)."""
    onext, oreward, oprob = task.outcome_arrays()
    return {"next": task.next, "reward": task.reward, "terminal": task.terminal,
            "starts": task.starts, "coords": task.coords, "outcome_next": onext,
            "outcome_reward": oreward, "outcome_prob": oprob}


def return_table(truth, task_params, gamma):
    """What the return_gap metric needs: the truth's arrays, the task's slip
    and episode cap, gamma."""
    from pqrep.metrics import return_table as table
    return table(truth, task_params.get("slip", 0.0), gamma, task_params.get("max_steps", 1000))


@functools.lru_cache(maxsize=16)
def _solved(key):
    """Policy iteration once per (task, gamma) in a process: a sweep's variants
    that change only the learners share one ground truth (their files are
    written each, with the same arrays).  Read-only, since it is shared."""
    from pqrep.ground_truth import solve
    task_params, gamma, require_positive = json.loads(key)
    truth = solve(make_task(**task_params), gamma, require_positive)
    for a in truth.values():
        a.flags.writeable = False
    return truth


def snapshot_episodes(run):
    """The episodes a run keeps a snapshot at: the checkpoints and its last."""
    return sorted(set(run["checkpoints"]) | {run["episodes"]})


_TRUTHS = {}  # (fingerprint, task) -> (task, truth): the last few read in this process
_TRUTHS_LOCK = threading.Lock()  # the learn jobs are threads
KEEP_TRUTHS = 8


def load_truth(path, task_params):
    """The ground truth and the task it belongs to; refuses a stale or foreign file.
    The learn jobs of a workflow share one process and a sweep's runs mostly
    one ground truth (its variants change the learners): a truth is read once
    per content, known by the fingerprint its writer left (issue 15: reading
    it was half of a test-grid run's time).  Read-only, since it is shared."""
    try:
        key = (provenance.fingerprint(path), json.dumps(task_params, sort_keys=True))
    except FileNotFoundError:
        raise io.ArtefactError(f"{path}: missing") from None
    hit = _TRUTHS.get(key)
    if hit is None:
        truth = io.load_npz(path, TRUTH_KEYS)
        task = make_task(**task_params)
        if truth["next"].shape != task.next.shape or not np.array_equal(truth["next"], task.next):
            raise io.ArtefactError(f"{path}: its transition table is not that of task {task_params}")
        for a in truth.values():
            a.flags.writeable = False
        with _TRUTHS_LOCK:
            while len(_TRUTHS) >= KEEP_TRUTHS:
                _TRUTHS.pop(next(iter(_TRUTHS)))
            _TRUTHS[key] = hit = (task, truth)
    return hit


def learn(truth_path, out, spec, log=None, threads=1, table=None):
    """One run.  `spec`: variant, regime, algo, seed, task, gamma, learners,
    epsilon, episodes, checkpoints (as the workflow's learn rule passes them).
    With `table`, the run's metrics are written there too, from the snapshots
    in memory (the same rows as run_metrics reads back from the file).
    Numba's threads (of this thread) are capped to the job's `threads`."""
    import numba

    from pqrep.learners import family
    from pqrep.run import run
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    task, truth = load_truth(truth_path, spec["task"])
    algo = spec["algo"]
    params = {**spec["learners"][family(algo)], "gamma": spec["gamma"]}
    checkpoints = snapshot_episodes(spec)
    name = f"{spec['variant']}/{spec['regime']}/{algo}/seed{spec['seed']}"

    def progress(done, total, counters):
        print(f"{name}: episode {done}/{total}, {counters[0]} steps, {counters[1]} backups",
              file=log or sys.stderr, flush=True)

    result = run(task, truth, algo, params, spec["regime"], spec["epsilon"], spec["seed"],
                 checkpoints, progress=progress, explore=spec["explore"])
    provenance.save_npz(out, {**result, "params": params_array(spec)})
    if table is not None:
        from pqrep.metrics import RUN_COLUMNS, run_rows
        io.save_rows(table, RUN_COLUMNS, run_rows(result, truth["Q"], truth["V"], truth["terminal"],
                                                  return_table(truth, spec["task"], spec["gamma"])))


def run_metrics(run_path, truth_path, out):
    """A run's metrics table from its .npz alone (the workflow's learn job
    writes it from memory; this reads a cached run back)."""
    from pqrep.metrics import RUN_COLUMNS, run_rows
    truth = io.load_npz(truth_path, TRUTH_KEYS)
    result = io.load_npz(run_path, RUN_KEYS)
    if result["Q"].shape[1:] != truth["Q"].shape:
        raise io.ArtefactError(f"{run_path}: Q has shape {result['Q'].shape[1:]}, "
                               f"the ground truth {truth['Q'].shape}")
    if not np.isfinite(result["Q"]).all():
        raise io.ArtefactError(f"{run_path}: Q holds NaN or infinity")
    spec = read_params(run_path)
    io.save_rows(out, RUN_COLUMNS, run_rows(result, truth["Q"], truth["V"], truth["terminal"],
                                            return_table(truth, spec["task"], spec["gamma"])))


def load_run_table(path, episodes):
    """A run's metrics table; refuses one that is truncated or not of this config."""
    from pqrep.metrics import RUN_COLUMNS
    table = io.load_csv(path, RUN_COLUMNS)
    if not (_complete_rows(table).all() and table.episode.tolist() == list(episodes)):
        raise io.ArtefactError(f"{path}: truncated or corrupt (expected one complete row for each "
                               f"of the episodes {list(episodes)})")
    return table


def _complete_rows(table):
    # value errors are NaN on a task with no Q* > 0 (CliffWalking): not a sign of truncation
    from pqrep.metrics import COUNTERS
    return table[["episode", *COUNTERS, "pct_learned"]].notna().to_numpy().all(axis=1)


def joined_run_tables(paths, episodes):
    """Every run's metrics table, one after another, and each one's rows: one
    read_csv over the files' rows joined, when they share the header (a
    sweep's 808 small tables took 4 s read one by one; the same parser reads
    the same cells, so the values are those of load_run_table).  None when a
    file is missing, has another header, does not parse, or is incomplete:
    then each is read alone, which names the first bad one."""
    import io as text_io

    import pandas as pd
    from pqrep.metrics import RUN_COLUMNS
    try:
        texts = [Path(path).read_text() for path in paths]
    except (OSError, UnicodeDecodeError):
        return None
    header = ",".join(RUN_COLUMNS) + "\n"
    if not texts or not all(t.startswith(header) for t in texts):
        return None
    bodies = [t[len(header):] for t in texts]
    bodies = [b if b.endswith("\n") or not b else b + "\n" for b in bodies]
    sizes = [b.count("\n") for b in bodies]
    try:
        frame = pd.read_csv(text_io.StringIO(header + "".join(bodies)))
    except Exception:  # noqa: BLE001 (read alone, the bad file is named)
        return None
    if len(frame) != sum(sizes):  # blank lines, which read_csv skips
        return None
    complete, episode = _complete_rows(frame), frame.episode.to_numpy()
    bounds = np.cumsum([0, *sizes])
    for a, b, e in zip(bounds[:-1], bounds[1:], episodes):
        if not (complete[a:b].all() and episode[a:b].tolist() == list(e)):
            return None
    return frame, sizes


def aggregate_tables(runs, paths, out_metrics, out_summary, spec):
    """`runs`: (variant, regime, algo, seed) of every run, `paths` their csv;
    `spec`: bootstrap (its settings) and episodes (variant -> the checkpoints
    every run of it must have)."""
    from pqrep import aggregate
    episodes, bootstrap = spec["episodes"], spec["bootstrap"]
    runs = [tuple(run) for run in runs]
    joined = joined_run_tables(paths, [episodes[v] for v, *_ in runs])
    if joined is not None:
        long = aggregate.wide_to_long(joined[0], runs, joined[1])
    else:
        long = aggregate.long_table([(*run, load_run_table(path, episodes[run[0]]))
                                     for run, path in zip(runs, paths)])
    io.save_csv(out_metrics, long)
    io.save_csv(out_summary, aggregate.summary(long, bootstrap["confidence"], bootstrap["resamples"],
                                               bootstrap["method"], bootstrap["seed"]))


def load_tables(summary_path, metrics_path):
    from pqrep import aggregate
    return (io.load_csv(summary_path, aggregate.SUMMARY_COLUMNS),
            io.load_csv(metrics_path, aggregate.LONG_COLUMNS))


def curves(summary_path, metrics_path, spec, png, pdf):
    """Figures 4, 5, 7-10: `spec` names variant, regime, metrics, algos, title, n_seeds."""
    from pqrep import figures
    summary, long = load_tables(summary_path, metrics_path)
    with figures.DRAWING:
        fig = figures.curves_figure(summary, long, spec["variant"], spec["regime"], spec["metrics"],
                                    spec["algos"], spec["title"], spec["n_seeds"])
        figures.save(fig, png, pdf)


def maps(truth_path, run_paths, spec, png, pdf):
    """Figure 6: the ground truth and the snapshot at spec["episode"] of each
    run, one row each, labelled by spec["labels"]."""
    from pqrep import figures
    truth = io.load_npz(truth_path, TRUTH_KEYS)
    rows = [("ground truth", truth["Q"])]
    for label, path in zip(spec["labels"], run_paths, strict=True):
        result = io.load_npz(path, RUN_KEYS)
        k = np.flatnonzero(result["episodes"] == spec["episode"])
        if k.size != 1:
            raise io.ArtefactError(f"{path}: has no snapshot at episode {spec['episode']}")
        rows.append((label, result["Q"][k[0]]))
    with figures.DRAWING:
        fig = figures.maps_figure(rows, spec["n_d"], spec["n_theta"], spec["title"])
        figures.save(fig, png, pdf)


def ablation(summary_path, metrics_path, spec, out):
    """A family's comparison figure, the same against compute (steps, backups,
    CPU seconds), and its table at the last checkpoint: the paths `out.png`,
    `out.pdf`, `out.compute_png`, `out.compute_pdf`, `out.table`."""
    from pqrep import figures
    summary, long = load_tables(summary_path, metrics_path)
    curves = [tuple(c) for c in spec["curves"]]
    with figures.DRAWING:
        fig = figures.ablation_figure(summary, long, curves, spec["regimes"], spec["metrics"], spec["title"])
        figures.save(fig, out.png, out.pdf)
        metric = spec.get("compute_metric", "value_error")
        fig = figures.compute_figure(summary, curves, spec["regimes"], metric,
                                     f"{spec['family']}: {metric.replace('_', ' ')} per unit of compute")
        figures.save(fig, out.compute_png, out.compute_pdf)
    wanted = set(curves)
    last = summary[[pair in wanted for pair in zip(summary.variant, summary.algo)]]
    last = last[last.episode == last.episode.max()]
    io.save_csv(out.table, last.reset_index(drop=True))


def sweep(summary_path, spec, png, pdf):
    """A family that sweeps one parameter: final metrics against its value."""
    from pqrep import aggregate, figures
    summary = io.load_csv(summary_path, aggregate.SUMMARY_COLUMNS)
    points = [tuple(p) for p in spec["points"]]
    with figures.DRAWING:
        fig = figures.sweep_figure(summary, points, spec["regimes"], ["value_error", "acc_semi"],
                                   spec["parameter"], f"{spec['family']}: final metrics against {spec['parameter']}")
        figures.save(fig, png, pdf)


def scale(summary_path, spec, out):
    """A family that changes the resolution: its scale table (`out.table`)
    and figure (`out.png`, `out.pdf`).  `spec`: family, points (variant, algo,
    states), regimes."""
    from pqrep import aggregate, figures
    from pqrep import scale as S
    summary = io.load_csv(summary_path, aggregate.SUMMARY_COLUMNS)
    table = S.table(summary, [tuple(p) for p in spec["points"]], spec["regimes"])
    io.save_csv(out.table, table)
    with figures.DRAWING:
        fig = figures.scale_figure(table, f"{spec['family']}: cost against the number of states")
        figures.save(fig, out.png, out.pdf)


def claims(summary_path, states, out, tasks_paths=(), readings_paths=()):
    """The claims table as `out.csv`, `out.md`, `out.html` (a page of its own)
    and `out.landing` (the short table the report opens on).  `states`:
    variant -> its number of states; `tasks_paths`: [tasks_claims.csv] when
    the config runs standard tasks; `readings_paths`: [readings_summary.csv]
    when it runs a reading search."""
    from pqrep import aggregate
    from pqrep import claims as K
    from pqrep import tasks_table as T
    tasks = io.load_csv(tasks_paths[0], T.CLAIM_COLUMNS) if tasks_paths else None
    readings = io.load_csv(readings_paths[0]) if readings_paths else None
    table = K.table(io.load_csv(summary_path, aggregate.SUMMARY_COLUMNS), states, tasks, readings)
    io.save_csv(out.csv, table)
    io.save_text(out.md, K.markdown(table))
    io.save_text(out.html, K.html_page(table, "The paper's claims beside what this replication measured"))
    io.save_text(out.landing, K.html(table, ("id", "claim", "verdict", "measured")))


def tasks(summary_path, truth_paths, spec, out):
    """Issue 17: every task of the config beside the robot's: `out.table`
    (tasks.csv), `out.claims`, `out.md` and the figures `out.png`/`out.pdf`
    (return gap against episodes) and `out.why_png`/`out.why_pdf` (PQ
    against the best baseline, and what stands against it).  `spec`: one
    (variant, label, beta) per ground truth of `truth_paths`."""
    from pqrep import aggregate, figures
    from pqrep import tasks_table as T
    summary = io.load_csv(summary_path, aggregate.SUMMARY_COLUMNS)
    info = {}
    for s, path in zip(spec, truth_paths, strict=True):
        truth = io.load_npz(path, TRUTH_KEYS)
        diag = T.diagnostics(truth, truth["coords"], s["beta"])
        info[s["variant"]] = (s["label"], *truth["Q"].shape, diag)
    frame = T.table(summary, info)
    verdicts = T.claims(frame)
    io.save_csv(out.table, frame)
    io.save_csv(out.claims, verdicts)
    io.save_text(out.md, T.markdown(frame, verdicts))
    with figures.DRAWING:
        figures.save(figures.tasks_figure(summary, frame), out.png, out.pdf)
        figures.save(figures.tasks_why_figure(frame, verdicts), out.why_png, out.why_pdf)


def reading_variants(plan):
    """variant, algo and, per run decision, the option its runs were made
    with (empty where the learner ignores the decision: readings with several
    of its options share the runs)."""
    import pandas as pd
    decisions = plan["run_decisions"]
    pairs = list(zip(plan["readings"], plan["assignment"]))
    used = {}
    for reading, chosen in pairs:
        for algo, variant in chosen.items():
            used.setdefault((variant, algo), reading)

    def ignored(algo, d):
        """Readings that differ in d alone always share algo's runs."""
        runs = {}
        for reading, chosen in pairs:
            others = tuple(reading[x] for x in decisions if x != d)
            runs.setdefault(others, set()).add(chosen[algo])
        return all(len(v) == 1 for v in runs.values())

    skip = {(algo, d) for algo in {a for _, a in used} for d in decisions if ignored(algo, d)}
    rows = [{"variant": variant, "algo": algo, **{d: "" if (algo, d) in skip else r[d] for d in decisions}}
            for (variant, algo), r in used.items()]
    return pd.DataFrame(rows, columns=["variant", "algo", *decisions])


def readings(summary_path, plan, out):
    """SPEC 8: every reading judged on claims 1 to 6 (`out.table`), what
    decides them (`out.summary`, `out.md`, `out.shares`), the run setting
    each learner's runs belong to (`out.variants`) and the specification
    curves (`out.png`, `out.pdf`).  `plan`: readings, assignment (see
    config.reading_plan), run_decisions, decisions (all, measures last),
    measures (decision -> option -> metric)."""
    from pqrep import aggregate, figures
    from pqrep import readings_judge as J
    summary = io.load_csv(summary_path, aggregate.SUMMARY_COLUMNS)
    table = J.judge(summary, plan["readings"], plan["assignment"], plan["measures"])
    words = {cid: w for cid, _, w, _ in J.PAPER_CLAIMS}
    brief, shares = J.summary_table(table, plan["decisions"], words)
    io.save_csv(out.table, table)
    io.save_csv(out.summary, brief)
    io.save_csv(out.shares, shares)
    io.save_text(out.md, J.markdown(brief))
    io.save_text(out.landing, brief.drop(columns=["the paper claims"]).to_html(index=False, border=0))
    io.save_csv(out.variants, reading_variants(plan))
    with figures.DRAWING:
        fig = figures.specification_figure(table, plan["decisions"], J.THRESHOLDS,
                                           {cid: f"claim {cid}: {w}" for cid, w in words.items()})
        figures.save(fig, out.png, out.pdf)


def best_reading(summary_path, metrics_path, table_path, plan, out_dir):
    """The paper's figures 4, 5 and 7 to 10 (and 6 from the seed-0 snapshots)
    drawn from the runs of the reading that holds the most claims, into
    `out_dir` (fig4.png ...), with reading.txt naming it.  `plan` as for
    readings, with `curves` (figure -> regime, metrics, title), `maps`
    (figure -> regime, episode, title), `seed`, `n_seeds`, `grid` (n_d, n_theta)."""
    from pqrep import claims as K
    from pqrep import figures
    from pqrep import readings_judge as J
    from pqrep.config import PAPER
    summary, long = load_tables(summary_path, metrics_path)
    table = io.load_csv(table_path)
    held = (table.verdict == K.HOLDS).groupby(table.reading).sum()
    k = int(held.idxmax())  # the first of those that hold the most
    reading, chosen = plan["readings"][k], plan["assignment"][k]
    metric = J.error_metric(reading, plan["measures"])
    s = J.reading_summary(J.by_setting(summary), chosen, metric)
    m = J.reading_summary(J.by_setting(long), chosen, metric)
    out_dir = Path(out_dir)
    name = ", ".join(f"{d} {o}" for d, o in reading.items())
    with figures.DRAWING:
        for fig, (regime, metrics, title) in plan["curves"].items():
            f = figures.curves_figure(s, m, PAPER, regime, metrics, ["pq", "qlambda"],
                                      "\n".join(textwrap.wrap(f"{title} (reading: {name})", 60)),
                                      plan["n_seeds"])
            figures.save(f, out_dir / f"{fig}.png", out_dir / f"{fig}.pdf")
        for fig, (regime, episode, title) in plan["maps"].items():
            truth = io.load_npz(f"results/ground_truth/{chosen['pq']}.npz", TRUTH_KEYS)
            rows = [("ground truth", truth["Q"])]
            for label, algo in (("Q(λ)", "qlambda"), ("PQ", "pq")):
                run = io.load_npz(f"results/runs/{chosen[algo]}/{regime}/{algo}/seed{plan['seed']}.npz", RUN_KEYS)
                rows.append((label, run["Q"][list(run["episodes"]).index(episode)]))
            f = figures.maps_figure(rows, *plan["grid"], "\n".join(
                textwrap.wrap(f"{title} in {episode} episodes (reading: {name})", 90)))
            figures.save(f, out_dir / f"{fig}.png", out_dir / f"{fig}.pdf")
    io.save_text(out_dir / "reading.txt", f"reading {k}: {name}; holds {int(held[k])} of 6 claims\n")


def manifest(record_paths, truth_paths, out, about):
    """`about`: repo (the checkout), config_files and config_overrides (what
    --configfile and --config gave), config (validated)."""
    repo = about["repo"]
    m = provenance.build_manifest(record_paths, truth_paths, repo, Path(repo) / "src" / "pqrep")
    io.save_json(out, {k: about[k] for k in ("config_files", "config_overrides", "config")} | m)


class StageError(Exception):
    """A stage refused a bad artefact or parameter; the message is one line."""


class job_context:
    """`with job_context(smk) as log:` around a stage in a rule's `run:` block.
    Snakemake runs these jobs in threads of its own process (the default
    profile's `force-use-threads`), so nothing global is swapped: progress goes
    to `log`, the rule's log file.  On success the job's provenance record is
    written (output `prov`); a bad artefact or parameter fails the job with a
    StageError of one line naming it (also in the log)."""

    def __init__(self, smk):
        self.smk = smk
        self.log_path = smk.log[0] if smk.log else None

    def __enter__(self):
        self.t0 = time.perf_counter()
        self.log = open(self.log_path, "w") if self.log_path else sys.stderr
        return self.log

    def __exit__(self, kind, error, tb):
        if error is None and hasattr(self.smk.output, "prov"):
            provenance.write_record(self.smk)
        if isinstance(error, (io.ArtefactError, ValueError, FloatingPointError)):
            print(f"pqrep: {error}", file=self.log)
        elif error is None:
            print(f"{self.smk.rule}: done in {time.perf_counter() - self.t0:.2f} s", file=self.log)
        if self.log_path:
            self.log.close()
        if isinstance(error, (io.ArtefactError, ValueError, FloatingPointError)):
            raise StageError(f"pqrep: {error}") from None
        return False


class script_context:
    """`with script_context(snakemake):` around a stage in a workflow script:
    progress goes to the rule's log; on success the job's provenance record is
    written (output `prov`); a bad artefact or parameter ends the job with one
    line naming it (in the log and on the terminal), no traceback."""

    def __init__(self, smk):
        self.smk = smk
        self.log_path = smk.log[0] if smk.log else None

    def __enter__(self):
        self.terminal = sys.stderr
        if self.log_path:
            sys.stderr = open(self.log_path, "w")
        return self

    def __exit__(self, kind, error, tb):
        if self.log_path:
            sys.stderr.close()
            sys.stderr = self.terminal
        if error is None and hasattr(self.smk.output, "prov"):
            provenance.write_record(self.smk)
        if isinstance(error, (io.ArtefactError, ValueError, FloatingPointError)):
            line = f"pqrep: {error}"
            if self.log_path:
                with open(self.log_path, "a") as f:
                    print(line, file=f)
            print(line, file=self.terminal)
            sys.exit(1)
        return False
