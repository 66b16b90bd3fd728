"""`pqrep audit` on a finished test run, and on copies of it with one fault each."""
import json
import platform
import shutil
import tomllib

import pandas as pd
import pytest
import yaml

from pqrep.audit import run_audit
from pqrep.cli import main
from pqrep.measure.aggregate import COUNTED
from pqrep.measure.metrics import METRICS
from pqrep.workflow import config, plan

from workflow_helpers import ROOT, TEST_CONFIG


@pytest.fixture
def copy(done, tmp_path):
    """A copy of the finished run's results/ that a test may damage."""
    shutil.copytree(done / "results", tmp_path / "results")
    return tmp_path


def planned_counts():
    """(runs, checkpoints) of the test config, from its plan (a run two variants
    share counts under both names: metrics.csv has its rows twice)."""
    built = plan.build(config.load([config.DEFAULT_FILE, TEST_CONFIG]))
    return len(built.runs), len(built.cfg["run"]["checkpoints"])


def failures(audit):
    return [f for _, _, fs in audit.checks for f in fs]


def test_audit_passes_on_a_fresh_run(done, capsys):
    audit = run_audit(done / "results", rerun=2)
    assert audit.ok, audit.report()
    names = [name for name, _, _ in audit.checks]
    assert names == ["files vs manifest sha256", "files the manifest does not know", "parameters vs config", "metrics.csv vs snapshots",
                     "summary.csv vs metrics.csv", "each variant's tables vs the whole", "runs recomputed from scratch"]
    checked = dict((name, n) for name, n, _ in audit.checks)
    runs, checkpoints = planned_counts()
    # runs x checkpoints x metrics (the paper's and the counts: decreases, overshoots, ...)
    assert checked["metrics.csv vs snapshots"] == runs * checkpoints * (len(METRICS) + len(COUNTED))
    assert checked["runs recomputed from scratch"] == 2
    assert main(["audit", str(done / "results")]) == 0
    out = capsys.readouterr()
    assert "audit: all checks hold" in out.out
    # what it is doing, on stderr as it goes
    assert f"pqrep audit: metrics of {runs} of {runs} runs recomputed from their snapshots" in out.err.splitlines()


def test_audit_never_writes(done):
    before = {p: p.stat().st_mtime_ns for p in (done / "results").rglob("*")}
    run_audit(done / "results", rerun=1)
    assert {p: p.stat().st_mtime_ns for p in (done / "results").rglob("*")} == before


def test_flipped_byte_in_a_run(copy):
    path = copy / "results/runs/paper/self/pq/seed1.npz"
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0x01
    path.write_bytes(bytes(data))
    audit = run_audit(copy / "results")
    assert not audit.ok
    assert any(f.startswith("results/runs/paper/self/pq/seed1.npz: sha256") for f in failures(audit))


def test_edited_row_of_metrics_csv(copy):
    path = copy / "results/tables/metrics.csv"
    lines = path.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if ",pct_learned," in line and line.startswith("paper,directed,pq,0,40,"))
    cells = lines[k].split(",")
    cells[-1] = str(float(cells[-1]) + 0.01)
    lines[k] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    fs = failures(run_audit(copy / "results"))
    assert any(f.startswith("results/tables/metrics.csv: sha256") for f in fs)
    assert any("paper/directed/pq/seed0 episode 40 pct_learned" in f for f in fs)
    assert any(f.startswith("summary.csv: paper/directed/pq episode 40 pct_learned") for f in fs)


def test_rows_at_an_episode_without_a_snapshot(copy):
    path = copy / "results/tables/metrics.csv"
    lines = path.read_text().splitlines()
    lines = [line.replace("paper,directed,pq,0,40,", "paper,directed,pq,0,41,") for line in lines]
    path.write_text("\n".join(lines) + "\n")
    fs = failures(run_audit(copy / "results"))
    assert ("metrics.csv: results/runs/paper/directed/pq/seed0.npz: rows at episode 41, "
            "which the run has no snapshot of") in fs


def test_deleted_file(copy):
    (copy / "results/figures/fig5.pdf").unlink()
    fs = failures(run_audit(copy / "results"))
    assert "results/figures/fig5.pdf: missing" in fs


def test_unknown_file(copy):
    """A file the manifest does not know is a check of its own, told apart
    from a changed or missing artefact."""
    (copy / "results/figures/extra.png").write_bytes(b"\x89PNG")
    result = run_audit(copy / "results")
    assert failures(result) == ["results/figures/extra.png: not in the manifest (left by an earlier config? "
                                "`pqrep prune` removes what the workflow no longer plans)"]
    checks = {name: found for name, _, found in result.checks}
    assert checks["files vs manifest sha256"] == [] and len(checks["files the manifest does not know"]) == 1


def test_prune_removes_the_leftovers_and_the_audit_passes_after(copy, capsys):
    """`pqrep prune` asks Snakemake which files under results/ the tree's
    config does not use (--list-untracked), removes them and says so."""
    figure = copy / "results/figures/ablation_gone.png"
    figure.write_bytes(b"\x89PNG")
    run = copy / "results/runs/gone/self/pq/seed0.npz"
    run.parent.mkdir(parents=True)
    run.write_bytes(b"npz")
    assert not run_audit(copy / "results").ok
    assert main(["prune", str(copy / "results"), "--dry-run"]) == 0
    said = capsys.readouterr().out.splitlines()
    assert said == ["pqrep prune: would remove results/figures/ablation_gone.png",
                    "pqrep prune: would remove results/runs/gone/self/pq/seed0.npz",
                    "pqrep prune: would remove 2 files the workflow no longer plans"]
    assert figure.exists() and run.exists()
    assert main(["prune", str(copy / "results")]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "pqrep prune: removed 2 files the workflow no longer plans"
    assert not figure.exists() and not (copy / "results/runs/gone").exists()
    assert (copy / "results/runs/paper").is_dir() and (copy / "results/benchmarks").is_dir()
    assert run_audit(copy / "results").ok
    assert main(["prune", str(copy / "results")]) == 0  # nothing left to remove
    assert capsys.readouterr().out == "pqrep prune: removed 0 files the workflow no longer plans\n"


def test_prune_without_a_manifest_is_one_line(tmp_path, capsys):
    (tmp_path / "results").mkdir()
    assert main(["prune", str(tmp_path / "results")]) == 2
    assert capsys.readouterr().err == (f"pqrep: {tmp_path}/results/manifest.json: missing (run the workflow "
                                       "first: it names the config)\n")


def test_beta_changed_after_the_run(copy):
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg.setdefault("learners", {}).setdefault("pq", {})["beta"] = 0.3
    changed = copy / "changed.yaml"
    changed.write_text(yaml.safe_dump(cfg))
    fs = failures(run_audit(copy / "results", config_path=changed))
    stale = [f for f in fs if "stale" in f]
    # every pq run of the paper variant (2 regimes x 2 seeds), of slip_0.1 and of
    # continuous (2 seeds each), of scale_x2 (1 seed; scale_x1's is the paper's);
    # the beta variants set beta themselves
    assert len(stale) == 9
    assert "results/runs/paper/self/pq/seed0.npz: stale: learners.pq.beta is 0.2 in the run, 0.3 in the config" in stale


def test_missing_manifest_is_one_line(tmp_path, capsys):
    (tmp_path / "results").mkdir()
    assert main(["audit", str(tmp_path / "results")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "manifest.json: missing" in err


def test_manifest_entries(done):
    m = json.loads((done / "results/manifest.json").read_text())
    entry = m["artefacts"]["results/runs/paper/directed/qlambda/seed1.npz"]
    assert entry["rule"] == "learn"
    assert entry["wildcards"] == {"variant": "paper", "regime": "directed", "algo": "qlambda", "seed": "1"}
    assert entry["params"]["spec"]["learners"]["qlambda"]["lambda"] == 0.9
    assert list(entry["inputs"]) == ["results/ground_truth/paper.npz"]
    # every pinned run-time dependency of pyproject.toml, at its pin, and Python
    pins = dict(d.split("==") for d in tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"])
    assert m["versions"] == {"python": platform.python_version(), **pins}
    assert len(m["git"]["revision"]) == 40 and isinstance(m["git"]["dirty"], bool)
    assert m["config"]["run"]["seeds"] == [0, 1]
    # the config files from the checkout's root on: moving the checkout reruns nothing
    assert m["config_files"] == ["config/config.yaml", "config/test.yaml"]
    assert str(ROOT) not in json.dumps({k: m[k] for k in ("config_files", "config_overrides", "artefacts")})


def test_a_tree_against_the_published_docs(copy, published):
    """--published DOCS: every figure and table the docs publish (here those
    of the test tree, copied as `make docs` copies them) has this tree's bytes;
    one changed byte of a shipped table is one line naming it."""
    from pqrep.docs import published as pairs_of
    results = copy / "results"
    article = (results / "docs" / "article.md").read_text()
    pairs = [(made, shipped) for made, shipped in pairs_of(results, published, article) if made.is_file()]
    result = run_audit(results, published=published)
    checks = {name: (n, found) for name, n, found in result.checks}
    compared, found = checks["this tree vs the published docs"]
    cpu_drawn = [m for m, _ in pairs if m.name.startswith(("compute_", "scale_")) and m.suffix == ".png"]
    assert result.ok, result.report()
    assert compared == len(pairs) - len(cpu_drawn) > 10 and found == []
    table = published / "results" / "claims.csv"
    text = table.read_bytes()
    table.write_bytes(text.replace(b"holds", b"Holds", 1))
    found = {name: f for name, _, f in run_audit(results, published=published).checks}["this tree vs the published docs"]
    assert found == [f"results/tables/claims.csv: differs from the published {table}"]


def write_findings(readme, claims_csv):
    """A README whose findings table is claims.csv's (id, claim, verdict, measured)."""
    from pqrep.writeup import claims as claim_rows
    made = claim_rows(pd.read_csv(claims_csv, keep_default_na=False))
    readme.write_text("| # | claim | verdict | measured |\n| --- | --- | --- | --- |\n" + "".join(
        f"| {cid} | {c['claim']} | **{c['verdict']}** | {c['measured']} |\n" for cid, c in made.items()))
    return made


def test_the_published_claims_are_judged_again_from_the_published_rows(copy, tmp_path):
    """docs/results alone: claims.csv judged again from claims_inputs.csv
    (the summary rows the claims stage judged), and the README's verdicts and
    figures against it; a changed verdict in either is one line naming the file."""
    from pqrep.audit import Audit, check_docs
    from pqrep.workflow import plan as planning
    tables = copy / "results" / "tables"
    docs = tmp_path / "docs"
    (docs / "results").mkdir(parents=True)
    for name in ("claims_inputs.csv", "claims.csv"):
        shutil.copyfile(tables / name, docs / "results" / name)
    readme = tmp_path / "README.md"
    made = write_findings(readme, tables / "claims.csv")
    the_plan = planning.build(config.load([config.DEFAULT_FILE, TEST_CONFIG]))
    audit = Audit()
    check_docs(docs, readme, the_plan, audit)
    assert audit.ok and [n for _, n, _ in audit.checks] == [len(made), len(made)]
    claims = docs / "results" / "claims.csv"
    claims.write_text(claims.read_text().replace(",holds,", ",partly,", 1))
    audit = Audit()
    check_docs(docs, readme, the_plan, audit)
    found = {name: f for name, _, f in audit.checks}
    assert len(found["claims judged again from docs/results"]) == 1
    assert found["claims judged again from docs/results"][0].startswith(f"{claims}: claim ")
    assert len(found["README's findings vs claims.csv"]) == 1  # the README still says what was judged


def test_the_repository_s_published_record_audits(capsys):
    """On this checkout, as on a fresh clone: the shipped tables and figures
    have their published fingerprints, docs/results/claims.csv is what the
    claims judge from docs/results/claims_inputs.csv under the shipped config,
    the README's findings are claims.csv's, and the article, replication.md
    and the README's blocks are what the templates render from docs/results."""
    assert main(["audit", str(ROOT / "no_results_here" / "results"), "--published", str(ROOT / "docs")]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-1] == "audit: all checks hold"
    checked = lines[1:-1]
    assert len(checked) == 4 and all(line.endswith(" ok") for line in checked)


def test_a_variant_table_that_is_not_its_rows_of_the_whole_is_named(copy):
    table = copy / "results" / "tables" / "variants" / "beta_0.1" / "summary.csv"
    table.write_text(table.read_text().replace("beta_0.1,directed,pq,80,pct_learned,2,",
                                               "beta_0.1,directed,pq,80,pct_learned,1,", 1))
    found = {name: f for name, _, f in run_audit(copy / "results").checks}
    assert found["each variant's tables vs the whole"] == ["results/tables/summary.csv: not the variants' tables "
                                                          "one after another"]


@pytest.fixture
def published(copy, tmp_path, monkeypatch):
    """docs/ and a README as `make docs` writes them from the test tree (which
    it refuses, being narrower than `make all`, and without printing the PDF)."""
    from pqrep import docs, printing
    monkeypatch.setattr(docs, "refuse_partial", lambda manifest: None)
    monkeypatch.setattr(printing, "pdf", lambda *args: None)
    results = copy / "results"  # the figures and tables of the shipped studies it has
    monkeypatch.setattr(docs, "FIGURES", {k: v for k, v in docs.FIGURES.items() if (results / "figures" / k).is_file()})
    monkeypatch.setattr(docs, "TABLES", [t for t in docs.TABLES if (results / "tables" / t).is_file()])
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n{docs.START}\n{docs.END}\n{docs.FIGURES_START}\n{docs.FIGURES_END}\n")
    docs.make_docs(copy / "results", tmp_path / "docs", readme)
    return tmp_path / "docs"


def test_the_published_record_is_checked_from_its_own_files(published):
    """The shipped tables and figures against their published fingerprints,
    the claims judged again, and the article, replication.md and the README's
    blocks rendered again from docs/results: one changed byte of a shipped
    table is one line naming it."""
    from pqrep.audit import Audit, check_published_record
    the_plan = plan.build(config.load([config.DEFAULT_FILE, TEST_CONFIG]))
    audit = Audit()
    check_published_record(published, the_plan, audit)
    checks = {name: (n, f) for name, n, f in audit.checks}
    assert audit.ok, audit.report()
    assert list(checks) == ["published files vs their fingerprints", "claims judged again from docs/results",
                            "README's findings vs claims.csv", "prose rendered again from docs/results"]
    assert checks["published files vs their fingerprints"][0] > 10 and checks["prose rendered again from docs/results"][0] == 3
    table = published / "results" / "diagnosis.csv"
    text = table.read_text()
    table.write_text(text.replace(",", ";", 1))
    audit = Audit()
    check_published_record(published, the_plan, audit)
    assert failures(audit) == [f"{table}: differs from the published fingerprint of results/tables/diagnosis.csv"]
    table.write_text(text)
    article = published / "article.md"
    article.write_text(article.read_text().replace("PQ", "PQ-learning", 1))
    audit = Audit()
    check_published_record(published, the_plan, audit)
    (found,) = failures(audit)
    assert found.startswith(f"{article}: line ") and "differs from the rendering" in found


def test_a_tree_against_the_published_fingerprints(copy, published, monkeypatch):
    """A tree of other config files than the published ones is compared on
    what a variant's settings alone make, one of the same on every published
    fingerprint; a differing run is one line."""
    manifest = json.loads((copy / "results" / "manifest.json").read_text())
    from pqrep.audit import Audit, check_fingerprints
    audit = Audit()
    check_fingerprints(copy, manifest, published, audit)
    ((name, n, found),) = audit.checks
    assert name == "this tree vs published fingerprints (what a variant makes)" and found == []
    assert n == sum(p.startswith(("results/runs/", "results/ground_truth/", "results/tables/variants/",
                                  "results/figures/")) for p in manifest["artefacts"])
    from pqrep import docs
    monkeypatch.setattr(docs, "SHIPPED", docs.config_files(manifest))  # as if the test config were shipped
    audit = Audit()
    check_fingerprints(copy, manifest, published, audit)
    ((name, n, found),) = audit.checks
    rows = (published / "results" / "fingerprints.csv").read_text().splitlines()[1:]
    assert name == "this tree vs published fingerprints" and found == [] and n == len(rows) > 100
    run = "results/runs/paper/self/pq/seed0.npz"
    manifest["artefacts"][run]["fingerprint"] = "0" * 64
    audit = Audit()
    check_fingerprints(copy, manifest, published, audit)
    assert failures(audit) == [f"{run}: differs from its published fingerprint"]
