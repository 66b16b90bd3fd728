"""Bad input, interruption, corruption, determinism and safety."""
import json
import os
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from pqrep import artefacts
from pqrep.cli import main
from pqrep.layout import RUN_COUNTERS
from pqrep.provenance import TIMING_FIGURES
from pqrep.learners import registry
from pqrep.learners.run import run
from pqrep.workflow import config, plan
from pqrep.workflow.stages.learn import run_metrics
from pqrep.workflow.stages.truth import task_arrays

from workflow_helpers import ROOT, SNAKEMAKE, TEST_CONFIG, forked_snakemake, snakemake

TEST = yaml.safe_load(TEST_CONFIG.read_text())

# (name, config text, what the one-line message must name)
BAD = [
    ("wrong type", "gamma: high\n", "gamma"),
    ("gamma above 1", "gamma: 1.5\n", "gamma"),
    ("negative epsilon", "regimes: {self: {epsilon: -0.1}}\n", "regimes.self.epsilon"),
    ("beta 0", "learners: {pq: {beta: 0}}\n", "learners.pq.beta"),
    ("typo", "learners: {pq: {betta: 0.2}}\n", "learners.pq.betta"),
    ("unknown top key", "gama: 0.9\n", "gama"),
    ("unknown algorithm", "run: {algos: [pq, td0]}\n", "run.algos"),
    ("unknown regime", "run: {regimes: [self, teacher]}\n", "run.regimes"),
    ("unknown metric", "ablations: {x: {metrics: [value_eror], variants: {a: {}}}}\n", "ablations.x.metrics.0"),
    ("empty seeds", "run: {seeds: []}\n", "run.seeds"),
    ("duplicate seeds", "run: {seeds: [0, 0]}\n", "run.seeds"),
    ("ablation overrides unknown", "ablations: {x: {variants: {x1: {learners.pq.betta: 1}}}}\n",
     "learners.pq.betta"),
    ("two ablations one name", "ablations:\n  x: {variants: {a: {}}}\n  x: {variants: {b: {}}}\n", "'x'"),
    ("two variants one name", "ablations: {x: {variants: {a: {}}}, y: {variants: {a: {}}}}\n", "'a'"),
    ("variant named ../x", "ablations: {x: {variants: {'../x': {}}}}\n", "../x"),
    ("variant named a/b", "ablations: {x: {variants: {'a/b': {}}}}\n", "a/b"),
    ("variant with a space", "ablations: {x: {variants: {'a b': {}}}}\n", "a b"),
    ("family named ..", "ablations: {'..': {variants: {a: {}}}}\n", "ablations.."),
    ("resolution", "task: {d_bin: 3}\n", "d_bin"),
    ("theta resolution", "task: {theta_bin: 0.7}\n", "theta_bin"),
    ("checkpoint beyond episodes", "run: {episodes: 100, checkpoints: [10, 200]}\n", "run.checkpoints"),
    ("decreasing checkpoints", "run: {checkpoints: [20, 10]}\n", "run.checkpoints"),
    ("ablation value out of range", "ablations: {x: {variants: {a: {gamma: 2}}}}\n", "gamma"),
    ("not a mapping", "- 1\n- 2\n", "mapping"),
    ("python tag", "gamma: !!python/object/apply:os.system ['true']\n", "python/object"),
]


@pytest.mark.parametrize("name, text, field", BAD, ids=[b[0] for b in BAD])
def test_bad_config_console_script(tmp_path, capsys, name, text, field):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    assert main(["validate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and field in err and "Traceback" not in err


# Snakemake reads --configfile files itself before the workflow starts, and
# refuses these with its own message (the workflow never sees them)
SNAKEMAKE_REFUSES = {"not a mapping": "keys at top level", "python tag": "not valid JSON or YAML"}


def workflow_lines(p):
    assert "Traceback" not in p.stdout + p.stderr
    return [line for line in p.stderr.splitlines() if line.startswith("pqrep:")]


@pytest.mark.parametrize("name, text, field", BAD, ids=[b[0] for b in BAD])
def test_bad_configfile_stops_the_workflow_before_any_job(tmp_path, capsys, name, text, field):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    work = tmp_path / "work"
    p = forked_snakemake(work, "--cores", "1", "--configfile", str(bad))
    assert p.returncode != 0
    assert not (work / "results").exists()
    if name in SNAKEMAKE_REFUSES:
        assert SNAKEMAKE_REFUSES[name] in p.stderr and not workflow_lines(p)
        return
    lines = workflow_lines(p)
    assert len(lines) == 1 and lines[0].startswith("pqrep: config error: ") and field in lines[0]
    # the very line `pqrep validate` prints for the same file
    main(["validate", str(bad)])
    assert lines[0].removeprefix("pqrep: config error: ") == capsys.readouterr().err.strip().removeprefix("pqrep: ")


def as_config_values(text):
    """A config text as `--config KEY=VALUE` arguments, one per top-level key."""
    def flow(v):
        if isinstance(v, (dict, list)):
            return yaml.safe_dump(v, default_flow_style=True, width=10**6).strip()
        return str(v)
    return [f"{k}={flow(v)}" for k, v in yaml.safe_load(text).items()]


# cases a --config value can say (not: a key given twice, a YAML tag, a list)
BAD_VALUES = [b for b in BAD if b[0] not in ("two ablations one name", "not a mapping", "python tag")]


@pytest.mark.parametrize("name, text, field", BAD_VALUES, ids=[b[0] for b in BAD_VALUES])
def test_bad_config_value_stops_the_workflow_before_any_job(tmp_path, name, text, field):
    work = tmp_path / "work"
    p = forked_snakemake(work, "--cores", "1", "--configfile", str(TEST_CONFIG),
                         "--config", *as_config_values(text))
    assert p.returncode != 0
    lines = workflow_lines(p)
    assert len(lines) == 1 and lines[0].startswith("pqrep: config error: ") and field in lines[0]
    assert lines[0].endswith("(set by --config)")
    assert not (work / "results").exists()


def planned(p):
    """rule -> number of jobs, from the table of a dry run."""
    assert p.returncode == 0, p.stderr[-2000:]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", p.stdout, re.M)}


def runs_of(files, overrides=None):
    """The runs the workflow computes for config/config.yaml and `files`, by its plan."""
    return len(plan.build(config.load([config.DEFAULT_FILE, *files], overrides)).computed)


def test_no_config_flag_is_ignored(tmp_path):
    """--configfile and --config each change what runs; several files merge in
    order; the old --config file= stops with one line."""
    work = tmp_path / "work"
    default = planned(forked_snakemake(work, "-n"))
    test = planned(forked_snakemake(work, "-n", "--configfile", str(TEST_CONFIG)))
    one_seed = tmp_path / "one_seed.yaml"
    one_seed.write_text("run: {seeds: [0]}\n")
    merged = planned(forked_snakemake(work, "-n", "--configfile", str(TEST_CONFIG), str(one_seed)))
    reversed_ = planned(forked_snakemake(work, "-n", "--configfile", str(one_seed), str(TEST_CONFIG)))
    value = planned(forked_snakemake(work, "-n", "--configfile", str(TEST_CONFIG),
                                     "--config", "run={seeds: [0]}"))
    no_ablations = planned(forked_snakemake(work, "-n", "--config", "ablations={}"))
    # the jobs each config plans are the runs its plan computes (a run two variants share, once)
    assert default["learn"] == runs_of([]) and test["learn"] == runs_of([TEST_CONFIG])
    assert merged["learn"] == value["learn"] == runs_of([TEST_CONFIG, one_seed])
    assert test["learn"] > merged["learn"]  # one seed instead of two
    assert reversed_["learn"] == test["learn"]  # the later file wins
    # without ablations, the paper's runs alone: each seed, regime and learner once, one ground truth
    paper = config.load([config.DEFAULT_FILE])["run"]
    assert no_ablations["learn"] == runs_of([], {"ablations": {}}) == \
        len(paper["seeds"]) * len(paper["regimes"]) * len(paper["algos"])
    assert no_ablations["ground_truth"] == len(plan.build(config.load([config.DEFAULT_FILE], {"ablations": {}})).truths) == 1
    p = forked_snakemake(work, "-n", "--config", f"file={TEST_CONFIG}")
    assert p.returncode != 0 and workflow_lines(p) == [
        "pqrep: config error: --config file=...: not read any more; select a config with --configfile FILE"]


def test_a_key_given_twice_in_a_second_file_is_refused(tmp_path):
    twice = tmp_path / "twice.yaml"
    twice.write_text("gamma: 0.9\ngamma: 0.95\n")
    p = forked_snakemake(tmp_path / "work", "-n", "--configfile", str(TEST_CONFIG), str(twice))
    assert workflow_lines(p) == [f"pqrep: config error: {twice}: not a valid config at line 2: "
                                 "the key 'gamma' is given twice"]


def test_yte_templates_are_not_run_by_pqrep(tmp_path, capsys):
    """pqrep's own loader runs nothing.  Snakemake reads a --configfile first
    and runs its YTE templates by design: the workflow then refuses the file,
    but after the template ran (docs/replication.md says so)."""
    marker = tmp_path / "pwned"
    bad = tmp_path / "bad.yaml"
    bad.write_text(f'__use_yte__: true\ngamma: ?f"{{__import__(\'os\').system(\'touch {marker}\')}}"\n')
    assert main(["validate", str(bad)]) == 2
    assert "__use_yte__: unknown key" in capsys.readouterr().err
    assert not marker.exists()
    p = forked_snakemake(tmp_path / "work", "-n", "--configfile", str(bad))
    assert p.returncode != 0 and workflow_lines(p) == ["pqrep: config error: __use_yte__: unknown key"]


def manifest_fingerprints(work):
    m = json.loads((work / "results/manifest.json").read_text())
    return {path: e["fingerprint"] for path, e in m["artefacts"].items()}


@pytest.mark.slow  # the workflow run twice more: make test-slow (CI runs it)
def test_sigkill_mid_learning_then_rerun_gives_the_same_results(done, tmp_path):
    work = tmp_path / "killed"
    work.mkdir()
    cmd = [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "--directory", str(work), "--cores", "2",
           "--configfile", str(TEST_CONFIG)]
    env = {**os.environ, "NUMBA_CACHE_DIR": str(ROOT / ".numba_cache")}
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True, env=env)
    deadline = time.time() + 300
    while time.time() < deadline and not list(work.glob("results/runs/*/*/*/seed*.npz")):
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    made = list(work.glob("results/runs/*/*/*/seed*.npz"))
    assert 0 < len(made) < 24, "the kill came too late to interrupt the learning jobs"
    assert not (work / "results/manifest.json").exists()
    snakemake(work, "--unlock")
    snakemake(work, "--cores", "2")
    assert not list(work.rglob("results/**/.*.tmp"))
    assert manifest_fingerprints(work) == manifest_fingerprints(done)
    assert main(["audit", str(work / "results")]) == 0


@pytest.fixture
def workdir_copy(done, tmp_path):
    work = tmp_path / "copy"
    shutil.copytree(done, work, symlinks=True)
    return work


def touch_newer(path):
    t = time.time() + 5
    os.utime(path, (t, t))


def test_truncated_npz_fails_its_stage_and_names_the_file(workdir_copy):
    work = workdir_copy
    path = work / "results/runs/paper/self/pq/seed0.npz"
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    touch_newer(path)
    before = (work / "results/tables/metrics.csv").read_bytes()
    p = snakemake(work, "--cores", "2", check=False)
    assert p.returncode != 0
    out = p.stdout + p.stderr
    assert "pqrep: results/runs/paper/self/pq/seed0.npz: corrupt or truncated" in out
    assert "Traceback" not in out
    assert (work / "results/tables/metrics.csv").read_bytes() == before  # nothing downstream rewritten
    # its reader, figure 6(a) (the run's metrics were written by its learn
    # job, from memory), failed, and its outputs are removed
    assert "Error in rule map_figure" in out and not (work / "results/figures/fig6a.png").exists()


def test_truncated_csv_fails_aggregation_and_names_the_file(workdir_copy):
    work = workdir_copy
    path = work / "results/runs/paper/directed/qlambda/seed1.csv"
    text = path.read_text()
    path.write_text(text[: len(text) // 2])
    touch_newer(path)
    tables = work / "results/tables"
    before = {name: (tables / name).read_bytes() for name in ("claims.csv", "readings.csv")
              if (tables / name).exists()}
    manifest = (work / "results/manifest.json").read_bytes()
    summary = (tables / "summary.csv").read_bytes()
    p = snakemake(work, "--cores", "2", check=False)
    assert p.returncode != 0
    assert "pqrep: results/runs/paper/directed/qlambda/seed1.csv: truncated or corrupt" in p.stdout + p.stderr
    # the failed job's tables (the variant's) are removed; what reads them is neither run nor touched
    assert not (tables / "variants/paper/metrics.csv").exists() and not (tables / "variants/paper/summary.csv").exists()
    assert (tables / "summary.csv").read_bytes() == summary
    assert "claims.csv" in before and {n: (tables / n).read_bytes() for n in before} == before
    assert (work / "results/manifest.json").read_bytes() == manifest  # not rewritten over a failed run


def test_nan_in_a_snapshot_fails_loudly(small_task, small_truth, tmp_path):
    truth = tmp_path / "truth.npz"
    artefacts.save_npz(truth, {**task_arrays(small_task), **small_truth})
    Q = np.zeros((1, 400, 4))
    Q[0, 7, 2] = np.nan
    bad = tmp_path / "run.npz"
    artefacts.save_npz(bad, {"episodes": np.array([10]), "Q": Q, **{c: np.array([1]) for c in RUN_COUNTERS},
                             "cpu_seconds": np.array([0.0]), "memory_bytes": np.array([Q[0].nbytes])})
    with pytest.raises(artefacts.ArtefactError, match="run.npz: Q holds NaN or infinity"):
        run_metrics(bad, truth, tmp_path / "out.csv")
    assert not (tmp_path / "out.csv").exists()


@pytest.mark.usefixtures("kernels")
def test_a_learner_that_produces_infinity_stops_the_run(small_task, small_truth, monkeypatch):
    from pqrep.learners.qlambda import Learner
    real = Learner.episodes

    def poisoned(self, n, Q, *args):
        real(self, n, Q, *args)
        if n:
            Q[3, 1] = np.inf
    monkeypatch.setattr(Learner, "episodes", poisoned)
    with pytest.raises(FloatingPointError, match="after episode 10"):
        run(small_task, small_truth, "qlambda", {}, "self", 0.8, 0, [10, 20])


def test_atomic_write_leaves_nothing_on_failure(tmp_path):
    target = tmp_path / "a.npz"
    artefacts.save_npz(target, {"x": np.arange(3)})
    before = target.read_bytes()
    with pytest.raises(ValueError):
        artefacts.save_npz(target, {"x": np.array([object()], dtype=object)})  # refused: no pickles
    assert target.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["a.npz"]


@pytest.mark.slow  # the workflow run twice more: make test-slow (CI runs it)
def test_cores_1_and_cores_2_give_the_same_results(done, tmp_path):
    work = tmp_path / "one_core"
    snakemake(work, "--cores", "1")
    a, b = manifest_fingerprints(work), manifest_fingerprints(done)
    assert a == b and len(a) > 80
    # every file without CPU times is byte-identical, figures included
    ma = json.loads((work / "results/manifest.json").read_text())["artefacts"]
    same = [p for p, e in ma.items() if e["sha256"] == e["fingerprint"]]
    assert any(p.endswith(".png") for p in same)
    for p in same:
        assert (work / p).read_bytes() == (done / p).read_bytes(), p
    for p in ma:  # the PDFs too, but those drawn against CPU seconds
        if p.endswith(".pdf") and not Path(p).name.startswith(TIMING_FIGURES):
            assert (work / p).read_bytes() == (done / p).read_bytes(), p


@pytest.mark.slow
def test_two_fresh_clones_give_the_same_results(tmp_path):
    if subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True).returncode:
        pytest.skip("not a git checkout")
    prints = []
    for name in ("a", "b"):
        clone = tmp_path / name
        subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
        cmd = [SNAKEMAKE, "-s", str(clone / "Snakefile"), "--directory", str(clone), "--cores", "2",
               "--configfile", str(clone / "config/test.yaml")]
        p = subprocess.run(cmd, capture_output=True, text=True,
                           env={**os.environ, "NUMBA_CACHE_DIR": str(clone / ".numba_cache")})
        assert p.returncode == 0, p.stderr[-3000:]
        prints.append(manifest_fingerprints(clone))
    assert prints[0] == prints[1]


@pytest.mark.usefixtures("kernels")
def test_snapshots_are_stored_compressed_and_lossless(tmp_path, small_task, small_truth):
    out = run(small_task, small_truth, "pq", {}, "directed", 0.4, 0, [10, 20, 40])
    a, b = tmp_path / "a.npz", tmp_path / "b.npz"
    artefacts.save_npz(a, out)
    artefacts.save_npz(b, out)
    assert a.read_bytes() == b.read_bytes()  # byte-stable
    back = artefacts.load_npz(a)
    for k, v in out.items():  # bit for bit, dtype and shape included
        assert back[k].dtype == v.dtype and back[k].shape == v.shape and back[k].tobytes() == v.tobytes()
    assert a.stat().st_size < 0.75 * sum(v.nbytes for v in out.values())  # 0.65 here, 0.03-0.4 on the paper grid
    with np.load(a) as z:  # any numpy reads it
        assert np.array_equal(z["Q"], out["Q"])


def test_pqrep_timed_without_a_command_is_one_line(capsys):
    """`pqrep timed NAME` with nothing to run: exit 2 and one line naming what
    is missing (it died with a NameError before)."""
    from pqrep import cli
    assert cli.main(["timed", "replicate"]) == 2
    err = capsys.readouterr().err
    assert err == "pqrep: timed: no command given (pqrep timed NAME -- COMMAND ...)\n"


# --- what `pqrep validate` knows before a job would --------------------------

LEARNER_DECL = ('LEARNER = {"family": "%s", "description": "d", "params": {}, '
                '"algos": {"%s": {"label": "X", "colour": "tab:red"}}}\n')


def learner_config(tmp_path, name, body):
    """A config adding the learner file `name`.py (LEARNER declared, then `body`)."""
    learner = tmp_path / f"{name}.py"
    learner.write_text(LEARNER_DECL % (name, name) + body)
    cfg = tmp_path / f"with_{name}.yaml"
    cfg.write_text(f"learner_files: [{learner}]\n"
                   f"ablations:\n  mine:\n    algos: [{name}]\n    variants: {{mine: {{}}}}\n")
    return learner, cfg


@pytest.mark.parametrize("name, body, error", [
    ("broken", "def f(:\n", "not valid Python (line 2: invalid syntax)"),
    ("missing_dep", "import not_a_module_anywhere\n",
     "does not import: ModuleNotFoundError: No module named 'not_a_module_anywhere'"),
    ("raising", "raise RuntimeError('a bug at import')\n", "does not import: RuntimeError: a bug at import"),
    ("no_class", "x = 1\n", 'defines no class Learner (docs/design.md, "A learner")'),
])
def test_validate_names_a_learner_file_that_a_job_could_not_run(tmp_path, capsys, monkeypatch, name, body, error):
    monkeypatch.setattr(registry, "_FAMILIES", dict(registry._FAMILIES))  # the learners it adds go after
    learner, cfg = learner_config(tmp_path, name, body)
    assert main(["validate", "--no-truths", str(cfg)]) == 2
    # a file that is not Python is refused while the config is read (learner_files.0), the others by validate
    where = "learner_files.0: " if name == "broken" else ""
    assert capsys.readouterr().err == f"pqrep: {where}{learner}: {error}\n"


def test_validate_names_a_family_that_is_not_its_file_s_name(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(registry, "_FAMILIES", dict(registry._FAMILIES))
    learner = tmp_path / "mine.py"
    learner.write_text(LEARNER_DECL % ("other", "other_algo"))
    cfg = tmp_path / "c.yaml"
    cfg.write_text(f"learner_files: [{learner}]\n")
    assert main(["validate", "--no-truths", str(cfg)]) == 2
    assert capsys.readouterr().err == \
        f"pqrep: learner_files.0: {learner}: LEARNER family 'other' must be the file's name 'mine'\n"


def test_validate_solves_the_ground_truths_and_names_one_that_fails_its_check(tmp_path, capsys):
    """CliffWalking costs -1 a step: V* < 0 where the paper's second
    assumption wants V* > 0; a job would stop on it, validate does first."""
    cfg = tmp_path / "cliff.yaml"
    cfg.write_text("ablations:\n  cliff:\n    algos: [pq]\n    variants:\n"
                   "      cliff: {task.name: cliffwalking, task.max_steps: 200, gamma: 0.99}\n")
    assert main(["validate", str(cfg)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pqrep: variant cliff: its ground truth: ") and "non-terminal states have V* <= 0" in err
    assert err.endswith("(ground_truth.require_positive: false allows it)\n") and err.count("\n") == 1
    assert main(["validate", str(TEST_CONFIG)]) == 0
    assert capsys.readouterr().out.rstrip().endswith("; 4 ground truths solved")
