"""The workflow's stages as plain functions of paths and parameters: the
Snakemake scripts and the `pqrep` console script both call these.  Each reads
only the artefacts of SPEC section 7 and writes its outputs atomically."""
import json
import sys
from pathlib import Path

import numpy as np

from pqrep import io
from pqrep.task import make_task

# Each stage imports what it alone needs (numba, pandas, scipy, matplotlib):
# a workflow job pays for its own imports only.

TRUTH_KEYS = ("next", "reward", "terminal", "V", "Q", "policy")
RUN_KEYS = ("episodes", "Q", "steps", "backups", "decreases", "cpu_seconds")


def params_array(params):
    """A run's parameters as JSON in a 0-d string array: readable with allow_pickle=False."""
    return np.array(json.dumps(params, sort_keys=True))


def read_params(path):
    """The parameters an artefact (.npz) carries."""
    try:
        return json.loads(io.load_npz(path, ("params",))["params"].item())
    except ValueError:
        raise io.ArtefactError(f"{path}: its parameters are not JSON") from None


def ground_truth(out, params):
    """`params`: task, gamma (and code, the hash of the code that made it)."""
    from pqrep.ground_truth import solve
    task = make_task(**params["task"])
    truth = solve(task, params["gamma"])
    io.save_npz(out, {"next": task.next, "reward": task.reward, "terminal": task.terminal,
                      **truth, "params": params_array(params)})


def snapshot_episodes(run):
    """The episodes a run keeps a snapshot at: the checkpoints and its last."""
    return sorted(set(run["checkpoints"]) | {run["episodes"]})


def load_truth(path, task_params):
    """The ground truth and the task it belongs to; refuses a stale or foreign file."""
    truth = io.load_npz(path, TRUTH_KEYS)
    task = make_task(**task_params)
    if truth["next"].shape != task.next.shape or not np.array_equal(truth["next"], task.next):
        raise io.ArtefactError(f"{path}: its transition table is not that of task {task_params}")
    return task, truth


def learn(truth_path, out, spec, log=None):
    """One run.  `spec`: variant, regime, algo, seed, task, gamma, learners,
    epsilon, episodes, checkpoints (as the workflow's learn rule passes them)."""
    from pqrep.learners import family
    from pqrep.run import run
    task, truth = load_truth(truth_path, spec["task"])
    algo = spec["algo"]
    params = {**spec["learners"][family(algo)], "gamma": spec["gamma"]}
    checkpoints = snapshot_episodes(spec)
    name = f"{spec['variant']}/{spec['regime']}/{algo}/seed{spec['seed']}"

    def progress(done, total, counters):
        print(f"{name}: episode {done}/{total}, {counters[0]} steps, {counters[1]} backups",
              file=log or sys.stderr, flush=True)

    result = run(task, truth, algo, params, spec["regime"], spec["epsilon"], spec["seed"],
                 checkpoints, progress=progress)
    io.save_npz(out, {**result, "params": params_array(spec)})


def run_metrics(run_path, truth_path, out):
    from pqrep.metrics import RUN_COLUMNS, run_rows
    truth = io.load_npz(truth_path, TRUTH_KEYS)
    result = io.load_npz(run_path, RUN_KEYS)
    if result["Q"].shape[1:] != truth["Q"].shape:
        raise io.ArtefactError(f"{run_path}: Q has shape {result['Q'].shape[1:]}, "
                               f"the ground truth {truth['Q'].shape}")
    if not np.isfinite(result["Q"]).all():
        raise io.ArtefactError(f"{run_path}: Q holds NaN or infinity")
    io.save_rows(out, RUN_COLUMNS, run_rows(result, truth["Q"], truth["V"], truth["terminal"]))


def load_run_table(path, episodes):
    """A run's metrics table; refuses one that is truncated or not of this config."""
    from pqrep.metrics import COUNTERS, RUN_COLUMNS
    table = io.load_csv(path, RUN_COLUMNS)
    complete = table[["episode", *COUNTERS, "pct_learned", "value_error_all"]].notna().all(axis=None)
    if not complete or table.episode.tolist() != list(episodes):
        raise io.ArtefactError(f"{path}: truncated or corrupt (expected one complete row for each "
                               f"of the episodes {list(episodes)})")
    return table


def aggregate_tables(runs, out_metrics, out_summary, bootstrap, episodes):
    """`runs`: (variant, regime, algo, seed, csv path) of every run;
    `episodes`: variant -> the checkpoints every run of it must have."""
    from pqrep import aggregate
    tables = [(v, r, a, s, load_run_table(path, episodes[v])) for v, r, a, s, path in runs]
    long = aggregate.long_table(tables)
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
    fig = figures.curves_figure(summary, long, spec["variant"], spec["regime"], spec["metrics"],
                                spec["algos"], spec["title"], spec["n_seeds"])
    figures.save(fig, png, pdf)


def maps(truth_path, runs, spec, png, pdf):
    """Figure 6: the ground truth and the snapshot at spec["episode"] of each
    run in `runs` (label, path), one row each."""
    from pqrep import figures
    truth = io.load_npz(truth_path, TRUTH_KEYS)
    rows = [("ground truth", truth["Q"])]
    for label, path in runs:
        result = io.load_npz(path, RUN_KEYS)
        k = np.flatnonzero(result["episodes"] == spec["episode"])
        if k.size != 1:
            raise io.ArtefactError(f"{path}: has no snapshot at episode {spec['episode']}")
        rows.append((label, result["Q"][k[0]]))
    fig = figures.maps_figure(rows, spec["n_d"], spec["n_theta"], spec["title"])
    figures.save(fig, png, pdf)


def ablation(summary_path, metrics_path, spec, png, pdf, table, compute_png, compute_pdf):
    """A family's comparison figure, the same against compute (steps, backups,
    CPU seconds), and its table at the last checkpoint."""
    from pqrep import figures
    summary, long = load_tables(summary_path, metrics_path)
    curves = [tuple(c) for c in spec["curves"]]
    fig = figures.ablation_figure(summary, long, curves, spec["regimes"], spec["metrics"], spec["title"])
    figures.save(fig, png, pdf)
    fig = figures.compute_figure(summary, curves, spec["regimes"], "value_error",
                                 f"{spec['family']}: value error per unit of compute")
    figures.save(fig, compute_png, compute_pdf)
    pairs = summary[["variant", "algo"]].apply(tuple, axis=1)
    last = summary[pairs.isin(curves)]
    last = last[last.episode == last.episode.max()]
    io.save_csv(table, last.reset_index(drop=True))


def sweep(summary_path, spec, png, pdf):
    """A family that sweeps one parameter: final metrics against its value."""
    from pqrep import aggregate, figures
    summary = io.load_csv(summary_path, aggregate.SUMMARY_COLUMNS)
    points = [tuple(p) for p in spec["points"]]
    fig = figures.sweep_figure(summary, points, spec["regimes"], ["value_error", "acc_semi"],
                               spec["parameter"], f"{spec['family']}: final metrics against {spec['parameter']}")
    figures.save(fig, png, pdf)


def claims(summary_path, out_csv, out_md):
    from pqrep import aggregate
    from pqrep import claims as K
    table = K.table(io.load_csv(summary_path, aggregate.SUMMARY_COLUMNS))
    io.save_csv(out_csv, table)
    io.save_text(out_md, K.markdown(table))


def manifest(record_paths, truth_paths, out, repo, config_file, cfg):
    from pqrep.provenance import build_manifest
    m = build_manifest(record_paths, truth_paths, repo, Path(repo) / "src" / "pqrep")
    io.save_json(out, {"config_file": str(config_file), "config": cfg, **m})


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
            from pqrep.provenance import write_record
            write_record(self.smk)
        if isinstance(error, (io.ArtefactError, ValueError, FloatingPointError)):
            line = f"pqrep: {error}"
            if self.log_path:
                with open(self.log_path, "a") as f:
                    print(line, file=f)
            print(line, file=self.terminal)
            sys.exit(1)
        return False
