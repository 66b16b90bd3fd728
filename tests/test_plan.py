"""The plan (pqrep.workflow.plan) and the code versions (pqrep.workflow.code_versions):
what the rules are given, and which jobs an edit of the library reruns."""
import ast
import os
import re
import shutil
import subprocess

import pytest

from pqrep import layout
from pqrep.workflow import code_versions, config, plan
from pqrep.workflow.runs import Run

from workflow_helpers import ENV, ROOT, SNAKEMAKE, TEST_CONFIG


@pytest.fixture(scope="module")
def test_plan():
    return plan.build(config.load([config.DEFAULT_FILE, TEST_CONFIG]))


def test_runs_and_their_sources(test_plan):
    # paper 8, beta 4, baselines 6, noise 4, continuous 2, scale 2 x 2
    assert len(test_plan.runs) == 28 and len(test_plan.computed) == 26
    # scale_x1 has the paper's setting: its runs are the paper's, its rows its own
    x1 = Run("scale_x1", "directed", "pq", 0)
    assert x1 in test_plan.runs and test_plan.source[x1] == Run("paper", "directed", "pq", 0)
    assert test_plan.source[Run("scale_x2", "directed", "pq", 0)] == Run("scale_x2", "directed", "pq", 0)
    assert x1.path("csv") == "results/runs/scale_x1/directed/pq/seed0.csv"
    # a run's spec is all it depends on; a shared run's differs only in its variant's name
    a, b = test_plan.run_spec(x1), test_plan.run_spec(test_plan.source[x1])
    assert {k: v for k, v in a.items() if k != "variant"} == {k: v for k, v in b.items() if k != "variant"}
    # ground truths shared by content too: the beta variants read the paper's
    assert test_plan.truths == ["paper", "slip_0.1", "continuous", "scale_x2"]
    assert test_plan.truth_path("beta_0.1") == "results/ground_truth/paper.npz"


def test_families_and_their_figures(test_plan):
    assert list(test_plan.families) == ["beta", "baselines", "noise", "continuous", "scale"]
    assert {f.study for f in test_plan.families.values()} == {"test"}
    assert test_plan.sweeps == ["beta", "noise", "continuous"] and test_plan.scales == ["scale"]
    spec = test_plan.ablation_spec("beta")
    assert spec["curves"] == [("paper", "pq"), ("beta_0.1", "pq"), ("beta_0.5", "pq")]
    assert spec["regimes"] == ["directed"]
    assert test_plan.sweep_spec("beta")["points"] == [(0.2, "paper", "pq"), (0.1, "beta_0.1", "pq"),
                                                      (0.5, "beta_0.5", "pq")]
    assert test_plan.scale_spec("scale")["points"] == [("scale_x1", "pq", 400), ("scale_x1", "qlambda", 400),
                                                       ("scale_x2", "pq", 1600), ("scale_x2", "qlambda", 1600)]
    # figure 6 reads the paper's seed-0 snapshots at the maps' episodes
    assert test_plan.maps == {"fig6a": ("self", 80, "Figure 6(a). Self-learning"),
                              "fig6b": ("directed", 20, "Figure 6(b). Teacher-directed learning")}
    assert test_plan.map_runs("fig6b") == [Run("paper", "directed", "qlambda", 0), Run("paper", "directed", "pq", 0)]
    # ... as the learn jobs' wildcards, zipped (expand(rules.learn.output.run, zip, ...))
    assert test_plan.computing(test_plan.map_runs("fig6b")) == {
        "variant": ["paper", "paper"], "regime": ["directed", "directed"], "algo": ["qlambda", "pq"], "seed": [0, 0]}


def test_claims_and_their_families(test_plan):
    assert test_plan.claims[9] == {"variant": "slip_0.1", "family": "noise"}
    assert test_plan.claims[11]["family"] == "scale"


def test_two_studies_declaring_one_family_are_refused(tmp_path):
    again = tmp_path / "again.yaml"
    again.write_text("ablations:\n  noise:\n    variants: {slip_0.3: {task.slip: 0.3}}\n")
    with pytest.raises(config.ConfigError) as e:
        config.load([config.DEFAULT_FILE, TEST_CONFIG, again])
    assert str(e.value) == f"ablations.noise: declared in {TEST_CONFIG} and in {again}"


def test_studies_given_together_unite(tmp_path):
    extra = tmp_path / "extra.yaml"
    extra.write_text("study: mine\nablations:\n  gamma:\n    algos: [pq]\n    variants: {g95: {gamma: 0.95}}\n")
    cfg = config.load([config.DEFAULT_FILE, TEST_CONFIG, extra])
    assert list(cfg["ablations"]) == ["beta", "baselines", "noise", "continuous", "scale", "gamma"]
    assert cfg["ablations"]["gamma"]["study"] == "mine" and cfg["ablations"]["beta"]["study"] == "test"
    # the default file's families count only when no other file declares a study
    assert list(config.load([config.DEFAULT_FILE])["ablations"]) == ["beta", "switches"]


# --- code versions ---------------------------------------------------------

def names(modules):
    return {str(p.relative_to(code_versions.ROOT)) for p in code_versions.closure(modules)}


def test_a_stage_s_closure_is_what_it_imports(test_plan):
    figures = names(("pqrep.workflow.stages.figures",))
    assert "plots/curves.py" in figures and "measure/aggregate.py" in figures
    # the learners' labels and colours come from the registry, never a kernel file
    assert "learners/registry.py" in figures
    assert not any(f.startswith("judge/") or f in ("learners/pq.py", "learners/common.py") for f in figures)
    learn = names((plan.LEARN_STAGE, "pqrep.learners.pq"))
    assert {"learners/pq.py", "learners/common.py", "tasks/task.py", "measure/metrics.py"} <= learn
    assert not any(f.startswith(("plots/", "judge/")) or f == "learners/qlambda.py" for f in learn)
    # the metrics' words are the figures', not the learners': rewording a figure reruns no learning run
    assert "measure/metric_records.py" in figures and "measure/metric_records.py" not in learn
    assert "judge/claims.py" in names(("pqrep.workflow.stages.claims",))
    assert "judge/claims.py" not in names(("pqrep.workflow.stages.readings",))  # it judges by judge/paper


def test_imports_inside_functions_count(tmp_path):
    pkg = tmp_path / "pqrep"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "a.py").write_text("def f():\n    from pqrep.sub import b\n    return b\n")
    (pkg / "sub" / "b.py").write_text("import os\nimport pqrep.c\n")
    (pkg / "c.py").write_text("x = 1\n")
    (pkg / "d.py").write_text("x = 2\n")
    got = {str(p.relative_to(pkg)) for p in code_versions.closure(("pqrep.a",), pkg)}
    assert got == {"__init__.py", "a.py", "sub/__init__.py", "sub/b.py", "c.py"}
    before = code_versions.version("pqrep.a", root=pkg)
    (pkg / "d.py").write_text("x = 3\n")  # not imported: the same version
    assert code_versions.version.__wrapped__("pqrep.a", root=pkg) == before
    (pkg / "c.py").write_text("x = 4\n")
    assert code_versions.version.__wrapped__("pqrep.a", root=pkg) != before


def planned_after_edit(done, tmp_path, edited):
    """Job counts of `snakemake -n` on the finished test run, from a copy of
    the checkout in which `edited` (a file of src/pqrep) gained a statement."""
    repo = tmp_path / "repo"
    repo.mkdir()
    shutil.copy(ROOT / "Snakefile", repo)
    for part in ("workflow", "src", "config", "profiles"):
        shutil.copytree(ROOT / part, repo / part, ignore=shutil.ignore_patterns("__pycache__"))
    if edited:
        with open(repo / "src" / "pqrep" / edited, "a") as f:
            f.write("\n_EDITED = True  # a statement that changes no result\n")
    # the copy's own test config: config files are named from the checkout's root on
    p = subprocess.run([SNAKEMAKE, "-s", str(repo / "Snakefile"), "--directory", str(done), "-n",
                        "--configfile", str(repo / "config" / "test.yaml")], capture_output=True, text=True,
                       timeout=300, env={**os.environ, **ENV})
    out = p.stdout + p.stderr
    assert p.returncode == 0, out[-3000:]
    return {m[0]: int(m[1]) for m in re.findall(r"^(\w+)\s+(\d+)$", out, re.M) if m[0] != "total"}


@pytest.mark.parametrize("edited, expected", [
    # no edit: nothing (no job's parameter names the checkout's path)
    (None, set()),
    # a plotting module: the figure jobs and what collects them (the scale
    # figure's job writes its table too, which the article reads)
    ("plots/style.py", {"manifest", "all", "article", "article_pdf", "curve_figure", "map_figure", "ablation",
                        "sweep", "scale", "diagnosis"}),
    # the claims table's module: the claims, and the article that reads them (and its PDF)
    ("judge/claims.py", {"manifest", "all", "claims", "article", "article_pdf"}),
])
def test_an_edit_replans_only_what_runs_the_edited_code(done, tmp_path, edited, expected):
    assert set(planned_after_edit(done, tmp_path, edited)) == expected


def test_a_learner_edit_replans_its_runs_and_what_reads_them(done, tmp_path):
    planned = planned_after_edit(done, tmp_path, "learners/dyna_q.py")
    assert planned["learn"] == 2  # variant baselines, directed, seeds 0 and 1
    assert "ground_truth" not in planned and planned["variant_tables"] == 1 and planned["aggregate"] == 1


def test_a_task_edit_replans_everything(done, tmp_path):
    planned = planned_after_edit(done, tmp_path, "tasks/task.py")
    assert planned["ground_truth"] == 4 and planned["learn"] == 26


# --- the rules and their files ------------------------------------------------

def rule_blocks():
    """rule name -> its text, for every rule of workflow/rules/."""
    smk = "".join(p.read_text() for p in sorted((ROOT / "workflow" / "rules").glob("*.smk")))
    parts = re.split(r"^\s*rule (\w+):$", smk, flags=re.M)
    return dict(zip(parts[1::2], parts[2::2]))


def test_every_rule_shows_its_files():
    """Each rule writes its outputs, log and benchmark as literal paths; every
    one that computes has a benchmark under results/benchmarks/<rule>/
    (ground_truth, cached between workflows, cannot); no rule is generated."""
    blocks = rule_blocks()
    assert {"ground_truth", "learn", "aggregate", "curve_figure", "map_figure", "ablation", "sweep", "scale",
            "claims", "diagnosis", "article", "article_pdf", "manifest", "audit"} <= set(blocks)
    smk = "".join(p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk"))
    assert not re.search(r"^\s*rule:$", smk, re.M) and "name:" not in smk  # no rule made in a loop
    for name, text in blocks.items():
        assert re.search(r'^\s*output:\n(\s*#.*\n)*\s*\w+=[^"\n]*"(results|logs)/', text, re.M), name
        benchmark = re.search(r'^\s*benchmark:\n\s*"([^"]+)"', text, re.M)
        if name == "ground_truth":
            assert benchmark is None
        else:
            assert benchmark and benchmark.group(1).startswith(f"{layout.BENCHMARKS}/{name}/"), name
        assert re.search(r'^\s*log:\n\s*"logs/', text, re.M), name


def test_each_provenance_record_is_named_after_an_output_of_its_rule():
    """The manifest reads a job's record at layout.provenance_path of its first output."""
    for name, text in rule_blocks().items():
        prov = re.search(r'prov="([^"]+)"', text)
        if prov is None:
            assert name in ("ground_truth", "manifest", "audit"), name  # a truth carries its parameters
            continue
        outputs = re.findall(r'"((?:results)/[^"]+)"', text.split("output:", 1)[1].split("prov=", 1)[0])
        outputs = [o.replace("{f}", "fig5") for o in outputs]  # best_reading's first figure: BEST_SHOWN[0]
        assert prov.group(1) in {layout.provenance_path(o) for o in outputs}, name


def test_the_tree_holds_what_the_manifest_covers(done):
    """Every file the test config's run made (its benchmarks and report aside)
    is an artefact of the manifest: 8 figures x (png, pdf);
    5 drawn families x (png, pdf, table, compute png, compute pdf); 3 sweeps x
    2; 1 scale x (png, pdf, table); metrics and summary, and the same of each of
    the 8 variants; the claims' csv, md,
    html, landing and the summary rows they were judged from; the
    diagnosis's png, pdf and four tables; the article's md, html,
    replication.md, readme.md, readme_figures.md and the summary rows they cite; the article's PDF; the 26 runs x (npz, csv); 4 ground
    truths; and a provenance record per job but the ground truths' (26 runs,
    the tables over runs, each variant's, 8 figures, 5 ablations, 3 sweeps, 1 scale, the
    claims, the diagnosis, the article, its PDF)."""
    import json
    manifest = json.loads((done / layout.MANIFEST).read_text())
    skip = (layout.BENCHMARKS, layout.MANIFEST, layout.REPORT)
    found = {str(p.relative_to(done)) for p in (done / layout.RESULTS).rglob("*")
             if p.is_file() and not str(p.relative_to(done)).startswith(skip)}
    assert found == set(manifest["artefacts"])
    assert len(found) == 8 * 2 + 5 * 5 + 3 * 2 + 3 + 2 + 8 * 2 + 5 + 6 + 6 + 1 + 26 * 2 + 4 + (26 + 1 + 8 + 8 + 5 + 3 + 1 + 4)
    assert {layout.run_path("paper", "self", "pq", 0), layout.truth_path("paper"), layout.table_path("summary.csv"),
            layout.figure_path("fig4.png"), layout.figure_path("ablation_beta.png"), layout.ARTICLE_PDF} <= found


# an artefact's path spelled out: "results/..." or the folder "results" itself
PATH_LITERAL = re.compile(r"""["'](results/[\w{.]|results["'])""")


def string_literals(path):
    """The string constants of a Python file, docstrings aside."""
    tree = ast.parse(path.read_text())
    docs = {id(n.body[0].value) for n in ast.walk(tree)
            if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef)) and n.body
            and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)}
    return [n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)
            and id(n) not in docs]


def test_no_artefact_path_outside_layout_and_the_rules():
    """Python code names an artefact's path through pqrep.layout alone; the
    rules write theirs (workflow/rules/), the same paths."""
    package = ROOT / "src" / "pqrep"
    spelled = [f"{p}: {s!r}" for p in sorted(package.rglob("*.py")) if p != package / "layout.py"
               for s in string_literals(p) if re.match(r"results/[\w{.]", s)]
    scripts = [ROOT / "Snakefile", *sorted((ROOT / "workflow").rglob("*.py"))]
    spelled += [f"{p}: {m.group(0)}" for p in scripts for m in PATH_LITERAL.finditer(p.read_text())]
    assert not spelled
    # the check sees one
    assert PATH_LITERAL.search('output: "results/tables/x.csv"') and PATH_LITERAL.search('run_audit("results")')
    learn = rule_blocks()["learn"]
    for ext in ("npz", "csv"):
        assert f'"{layout.RUN_PATH.format(variant="{variant}", regime="{regime}", algo="{algo}", seed="{seed}", ext=ext)}"' in learn
    assert f'"{layout.TRUTH_PATH}"' in rule_blocks()["ground_truth"]


def test_the_article_rule_reads_the_tables_the_plan_says_its_templates_read(done, test_plan):
    """workflow/rules/article.smk names its tables by their rules; they are the
    plan's written_tables (which the tests render the templates from)."""
    import json
    manifest = json.loads((done / layout.MANIFEST).read_text())
    read = [p for p in manifest["artefacts"][layout.doc_path("article.md")]["inputs"] if p.endswith(".csv")]
    assert sorted(read) == sorted(test_plan.written_tables()) and len(read) >= 7
