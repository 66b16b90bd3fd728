"""What a reader meets: every number of the written replication (the
article, docs/replication.md, the README's findings) is a value of a table,
the config or the paper's words, as `make all` renders them; `make docs`
copies them, stamped, from a tree every shipped study made; nothing points
outside the repository; the README's links resolve and its commands exist."""
import json
import math
import os
import re
import shlex
import shutil
import subprocess
from pathlib import Path

import pandas as pd
import pytest

from pqrep import artefacts, references, writeup
from pqrep.docs import END, SHIPPED, START, make_docs, stamp, write_readme

from test_readings import TINY, searched  # noqa: F401  (the tiny search's tree)
from workflow_helpers import ROOT

# a number in prose: not part of a name (fig4, slip_0.1, scale_x4)
NUMBER = re.compile(r"(?<![\w.\-^])\d[\d,]*(?:\.\d+)?")
LINK = re.compile(r"\]\([^)]*\)")  # a Markdown link's target: a path, not prose
README = ROOT / "README.md"


def prose_numbers(text: str) -> set[str]:
    """Every number a reader reads in rendered Markdown (link targets aside)."""
    return {n.rstrip(",") for n in NUMBER.findall(LINK.sub("]", text))}


def shown(value) -> set[str]:
    """The ways a value may be shown: as it is, as a share in percent, with
    0 to 3 decimals and thousands separators (computed here independently of
    pqrep.writeup's formats)."""
    if isinstance(value, bool):
        return set()
    if isinstance(value, str):
        out = set()
        for n in NUMBER.findall(value):
            out.add(n)
            plain = n.replace(",", "")
            if re.fullmatch(r"\d+", plain):
                out.add(f"{int(plain):,}")
        return out
    if isinstance(value, (int, float)) and math.isfinite(value):
        return {f"{x:,.{d}f}" for x in (value, 100 * value) for d in range(4)} | {str(value)}
    return set()


def values(obj) -> set[str]:
    """Every shown form of every value of a config (nested dicts and lists)."""
    if isinstance(obj, dict):
        return set().union(*(values(v) | shown(k) for k, v in obj.items())) if obj else set()
    if isinstance(obj, (list, tuple)):
        return set().union(*(values(v) for v in obj)) if obj else set()
    return shown(obj)


def allowed_numbers(tree, cfg) -> set[str]:
    """What the rendered prose may show: a value of a table of `tree`, of the
    config, of the paper's words of the claims (the claims table's column),
    or of a reference's bibliographic data."""
    out = values(cfg)
    for path in sorted((tree / "results" / "tables").glob("*.csv")):
        frame = pd.read_csv(path)
        for column in frame.columns:
            for v in frame[column].dropna().unique():
                out |= shown(v.item() if hasattr(v, "item") else v)
    for _, text in references.REFERENCES:
        out |= shown(text)
    for value in writeup.TASK.values():  # the task as the paper states it, from the code that builds it
        out |= values(value) if isinstance(value, tuple) else shown(value)
    return out


def unexplained(text: str, allowed: set[str]) -> set[str]:
    return {n for n in prose_numbers(text) if n not in allowed}


def rendered_config(tree):
    """The end-to-end run's config, as the workflow validated it (in its files' order)."""
    from pqrep.workflow import config
    return config.load([ROOT / "config" / "config.yaml", ROOT / "config" / "test.yaml"])


def test_every_number_of_the_written_replication_is_a_table_s_the_config_s_or_the_paper_s(done):
    """The article, replication.md and the README's findings, as `make all`
    rendered them from the end-to-end run's tables."""
    allowed = allowed_numbers(done, rendered_config(done))
    for name in writeup.RENDERED:
        text = (done / "results" / "docs" / name).read_text()
        assert len(prose_numbers(text)) >= 10, name  # the check sees the numbers
        assert unexplained(text, allowed) == set(), name
    table = [line for line in (done / "results" / "docs" / "readme.md").read_text().splitlines()
             if line.startswith("| ")]
    claims = pd.read_csv(done / "results" / "tables" / "claims.csv")
    assert len(table) == 2 + len(claims)  # the header, its rule and a row per claim


def test_with_a_reading_search_too(searched):  # noqa: F811  (the fixture imported above)
    """The reading counts, the deviations table and the search's findings, as
    rendered from the tiny search's tree (tests/test_readings.py)."""
    from pqrep.workflow import config
    cfg = config.load([ROOT / "config" / "config.yaml", ROOT / "config" / "test.yaml", TINY],
                      {"ablations": {}, "claims": {}})
    allowed = allowed_numbers(searched, cfg)
    article = (searched / "results" / "docs" / "article.md").read_text()
    assert "## Deviations: the choices the paper leaves open" in article
    summary = pd.read_csv(searched / "results" / "tables" / "readings_summary.csv")
    row = summary.iloc[0]
    assert f"{row['holds']} of {row['readings']} ({row['partly']} more partly)" in article
    for name in writeup.RENDERED:
        assert unexplained((searched / "results" / "docs" / name).read_text(), allowed) == set(), name


def test_a_number_typed_into_a_template_is_caught(done, tmp_path):
    """The check can fail: a template with a typed figure renders a number no
    table, config or paper word holds."""
    templates = tmp_path / "templates"
    shutil.copytree(ROOT / "workflow" / "templates", templates)
    readme = templates / "readme.md.j2"
    readme.write_text(readme.read_text() + "\nPQ learned 42.7% of the states in 3,917 episodes.\n")
    cfg = rendered_config(done)
    from pqrep.workflow import plan
    tables = [str(done / t) for t in plan.build(cfg).written_tables()]
    out = {name: tmp_path / name for name in writeup.RENDERED}
    writeup.write(tables, cfg, templates, out)
    allowed = allowed_numbers(done, cfg)
    assert unexplained(out["readme.md"].read_text(), allowed) == {"42.7", "3,917"}
    assert unexplained(out["article.md"].read_text(), allowed) == set()


def test_the_article_s_parameter_is_the_config_its_templates_read(done, tmp_path):
    """The article rule's `cfg` parameter (writeup.template_config) holds
    every config key a template reads (cfg.<key>.<family> for ablations), and
    the written replication from it is the one from the whole config."""
    read = set()
    for template in (ROOT / "workflow" / "templates").glob("*.j2"):
        read |= set(re.findall(r"\bcfg\.(\w+)(?:\.(\w+))?", template.read_text()))
    assert {key for key, _ in read} <= {*writeup.TEMPLATE_CONFIG, "ablations"}
    assert {family for key, family in read if key == "ablations"} <= set(writeup.TEMPLATE_FAMILIES)
    cfg = rendered_config(done)
    assert set(writeup.template_config(cfg)) < set(cfg)  # not the whole config
    from pqrep.workflow import plan
    tables = [str(done / t) for t in plan.build(cfg).written_tables()]
    whole = {name: tmp_path / "whole" / name for name in writeup.RENDERED}
    part = {name: tmp_path / "part" / name for name in writeup.RENDERED}
    writeup.write(tables, cfg, ROOT / "workflow" / "templates", whole)
    writeup.write(tables, writeup.template_config(cfg), ROOT / "workflow" / "templates", part)
    for name in writeup.RENDERED:
        assert part[name].read_bytes() == whole[name].read_bytes(), name


def test_prose_numbers_and_their_shown_forms():
    assert prose_numbers("fig4 at slip_0.1: PQ 43.9% [13.2, 74.6] of 1,152 (see [a](b.md#section-31))") == {
        "43.9", "13.2", "74.6", "1,152"}
    assert {"43.9", "44", "0.439", "0.44"} <= shown(0.439)
    assert "22,697" in shown("mean 22697 decreases") and "1,152" in shown(1152)


def test_the_readme_s_findings_are_the_rendered_ones_and_their_markers(tmp_path):
    """The README between its markers is results/docs/readme.md as `make docs`
    copied it; write_readme puts text there and refuses a README without them."""
    text = README.read_text()
    assert text.count(START) == 1 and text.count(END) == 1
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\n{START}\nold\n{END}\n\nafter\n")
    write_readme(readme, "| 1 | claim | **partly** |\n")
    assert readme.read_text() == f"# x\n\n{START}\n| 1 | claim | **partly** |\n{END}\n\nafter\n"
    readme.write_text("# no markers\n")
    with pytest.raises(artefacts.ArtefactError, match="has no findings markers"):
        write_readme(readme, "x")


def test_make_docs_refuses_a_tree_a_shipped_study_did_not_make(tmp_path):
    """After `make replicate` the tables hold the paper's claims alone: one line."""
    repo = tmp_path / "repo"
    (repo / "results").mkdir(parents=True)
    (repo / "README.md").write_text(f"{START}\n{END}\n")
    made_by = [str(repo / "config" / "config.yaml")]
    (repo / "results" / "manifest.json").write_text(json.dumps({"config_files": made_by}))
    with pytest.raises(artefacts.ArtefactError) as e:
        make_docs(repo / "results", repo / "docs", repo / "README.md")
    assert str(e.value) == ("results/ was made by config/config.yaml without config/studies/beyond.yaml "
                            "config/studies/readings.yaml config/studies/statements.yaml "
                            "config/studies/tasks.yaml (the last command was "
                            "narrower than `make all`): run `make all`, then `make docs`")
    assert not (repo / "docs").exists()
    # every shipped study: the refusal passes, and the next missing thing is named
    (repo / "results" / "manifest.json").write_text(json.dumps(
        {"config_files": [str(repo / f) for f in SHIPPED]}))
    with pytest.raises(artefacts.ArtefactError, match="missing .run `make all` first"):
        make_docs(repo / "results", repo / "docs", repo / "README.md")


def test_the_stamp_names_the_revision_and_the_config_files(tmp_path):
    manifest = {"config_files": [str(ROOT / f) for f in SHIPPED], "config_overrides": {},
                "git": {"revision": None, "dirty": False}}
    text = stamp(manifest, ROOT, "The tables the docs cite")
    assert text.splitlines()[0] == "# The tables the docs cite"
    assert "revision `unknown`" in text
    assert [line for line in text.splitlines() if line.startswith("- ")] == [f"- `{f}`" for f in SHIPPED]


def test_the_copies_in_docs_are_stamped():
    for folder in ("results", "figures"):
        text = (ROOT / "docs" / folder / "README.md").read_text()
        assert re.search(r"git revision `[0-9a-f]{40}`", text), folder
        assert all(f"- `{f}`" in text for f in SHIPPED), folder


def test_nothing_points_outside_the_repository():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout.split()
    # spelt in pieces, so that this file does not match itself
    outside = re.compile(r"\.\./" + "shared|" + "SPEC" + r"\.md|" + "ARCHITECTURE" + r"\.md")
    found = [f for f in files if f != "CHANGELOG.md" and (ROOT / f).is_file()
             and not f.endswith((".png", ".pdf")) and outside.search((ROOT / f).read_text(errors="replace"))]
    assert found == []


def test_the_readme_s_hand_written_guide_is_at_most_220_lines():
    """The project's rule: the README is a guide of at most 220 hand-written
    lines (its findings and its table of figures, written by the workflow,
    do not count)."""
    from pqrep.docs import FIGURES_END, FIGURES_START
    text = README.read_text()
    head, rest = text.split(START, 1)
    tail = rest.split(END, 1)[1]
    before, table = tail.split(FIGURES_START, 1)
    assert len((head + before + table.split(FIGURES_END, 1)[1]).splitlines()) <= 220


def anchor(heading: str) -> str:
    """The anchor GitHub gives a Markdown heading: lower case, its punctuation
    dropped (hyphens and underscores kept), each space a hyphen."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def test_every_link_of_the_readme_resolves():
    """Each link and image of the README into the checkout names a file of
    it, and each #anchor a heading of that file; each path of the checkout it
    names in backticks exists (results/ is the workflow's, absolute paths the
    machine's)."""
    text = README.read_text()
    targets = [t for t in re.findall(r"\]\(([^)\s]+)\)", text) if not re.match(r"[a-z]+:", t)]  # not a URL
    assert len(targets) >= 20
    for target in targets:
        path, _, name = target.partition("#")
        file = ROOT / path if path else README
        assert file.exists(), target
        if name:
            headings = re.findall(r"^#+ (.+)$", file.read_text(), re.M)
            assert name in {anchor(h) for h in headings}, target
    tops = {p.name for p in ROOT.iterdir()} - {"results"}
    named = [p for p in re.findall(r"`([\w.\-/]+)`", text) if "/" in p and p.split("/")[0] in tops]
    assert len(named) >= 10 and [p for p in named if not (ROOT / p).exists()] == []


def test_anchors_as_github_makes_them():
    assert anchor("Readings: the paper's open choices") == "readings-the-papers-open-choices"
    assert anchor("Metrics, at every checkpoint") == "metrics-at-every-checkpoint"
    assert anchor("The `semi` option (a_b)") == "the-semi-option-a_b"


def readme_commands() -> list[list[str]]:
    """Each command of the README's bash blocks as a shell splits it, its
    comments dropped and the variables the blocks set expanded."""
    blocks = re.findall(r"^```bash\n(.*?)^```$", README.read_text(), re.M | re.S)
    variables, commands = {}, []
    for line in "".join(blocks).splitlines():
        words = shlex.split(re.sub(r"\$(\w+)", lambda m: variables.get(m[1], m[0]), line), comments=True)
        if len(words) == 1 and re.fullmatch(r"\w+=.*", words[0]):
            name, value = words[0].split("=", 1)
            variables[name] = value
        elif words:
            commands.append(words)
    return commands


def readme_study(tmp_path) -> Path:
    """The README's example study, written where its commands name it."""
    (block,) = re.findall(r"^```yaml\n(# my_study\.yaml\n.*?)^```$", README.read_text(), re.M | re.S)
    study = tmp_path / "my_study.yaml"
    study.write_text(block)
    return study


def test_the_readme_s_commands_exist(tmp_path):
    """Every command of the README's blocks, and every `make TARGET` of its
    prose, runs something that exists: a Makefile target, a `pqrep` or
    `snakemake` command line their parsers accept (each file given to
    --configfile or --profile present; the example study is the README's
    own), or a script of the checkout."""
    from snakemake.cli import get_argument_parser
    from pqrep import cli

    targets = set(re.findall(r"^([\w-]+):", (ROOT / "Makefile").read_text(), re.M))
    text = README.read_text()
    made = set(re.findall(r"`make\s+([\w-]+)", text))
    assert {"replicate", "test", "all", "docs"} <= made <= targets, made - targets
    readme_study(tmp_path)
    snakemake = get_argument_parser()
    ran = set()
    for words in readme_commands():
        program, args = words[0], words[1:]
        ran.add(Path(program).name)
        if program == "make":
            assert set(args) <= targets, words
        elif program == ".venv/bin/pqrep":
            cli.parser().parse_args(args)  # an unknown command or option exits here
        elif program == ".venv/bin/snakemake":
            parsed = snakemake.parse_args(args)
            for given in map(str, parsed.configfile or []):  # my_study.yaml: the README's example
                assert all(f.is_file() for f in sorted(ROOT.glob(given)) or [tmp_path / given]), words
            assert all((ROOT / p).is_dir() for p in parsed.profile or [] if p != "YOUR_PROFILE"), words
        else:
            assert (ROOT / program).is_file() and os.access(ROOT / program, os.X_OK), words
    assert ran == {"make", "pqrep", "snakemake", "one_node.sh"}


def test_the_readme_s_example_study_validates(tmp_path, capsys):
    """`pqrep validate my_study.yaml` on the README's example (its ground
    truths aside: they are the paper's)."""
    from pqrep.cli import main
    assert main(["validate", "--no-truths", str(readme_study(tmp_path))]) == 0, capsys.readouterr().err


def test_the_conda_environment_pins_what_pyproject_pins():
    """workflow/envs/pqrep.yaml (the script rules' `conda:`, for `--sdm
    conda`) holds every run-time pin of pyproject.toml at the same version,
    but snakemake, which runs the scripts, and pqrep, imported from the
    checkout: a version changed in one must change in the other."""
    import tomllib

    import yaml
    pins = dict(d.split("==") for d in tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"])
    env = yaml.safe_load((ROOT / "workflow" / "envs" / "pqrep.yaml").read_text())["dependencies"]
    conda = dict(d.split("=") for d in env)
    conda["matplotlib"] = conda.pop("matplotlib-base")
    assert conda.pop("python") == "3.11"
    pins.pop("snakemake")
    assert conda == pins


def test_pqrep_timed_measures_the_command_and_renders_its_cost(tmp_path):
    """A command that holds 200 MiB and writes 3 MiB into results/: its row
    of command_NAME.tsv and of cost.md say so."""
    import sys
    (tmp_path / "results").mkdir()
    child = ("import time; x = bytearray(200 * 2**20); x[::4096] = b'1' * len(x[::4096]); "
             "open('results/out.bin', 'wb').write(bytes(3 * 2**20)); t = time.process_time(); "
             "exec('while time.process_time() - t < 0.5: pass')")
    pqrep = str(Path(sys.executable).parent / "pqrep")
    p = subprocess.run([pqrep, "timed", "--templates", str(ROOT / "workflow" / "templates"), "demo", "--",
                        sys.executable, "-c", child], cwd=tmp_path, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    row = pd.read_csv(tmp_path / "results" / "benchmarks" / "command_demo.tsv", sep="\t").iloc[0]
    assert row["results_mb"] == 3.0 and row["exit"] == 0
    assert row["max_rss_mb"] >= 200 and row["cpu_seconds"] >= 0.5 and row["wall_seconds"] >= row["cpu_seconds"] - 0.2
    cost = (tmp_path / "results" / "benchmarks" / "cost.md").read_text()
    assert "| `make demo` |" in cost and "| 3 MB |" in cost
    inline = (tmp_path / "results" / "benchmarks" / "cost_inline.md").read_text()  # the article's paragraph
    assert "| `make demo` |" in inline and "| 3 MB |" in inline
    failed = subprocess.run([pqrep, "timed", "x", "--", "no-such-command"], cwd=tmp_path, capture_output=True,
                            text=True)
    assert failed.returncode == 2 and failed.stderr.strip().splitlines() == [
        "pqrep: no-such-command: no such command (pqrep timed NAME -- COMMAND ...)"]


def test_the_article_s_cost_section_takes_the_measured_cost():
    """make docs puts results/benchmarks/cost_inline.md between the article's
    cost markers (kept, so that the audit can tell the cost from the prose),
    and refuses an article without them."""
    from pqrep.docs import COST_END, COST_START, REVISION, with_cost, without_measured
    article = f"# A{REVISION}\n\n## Computational cost\n\n{COST_START}\nnot measured here\n{COST_END}\n\n## Code\n"
    costed = with_cost(article, "| `make all` | 12 min |\n")
    assert costed == (f"# A{REVISION}\n\n## Computational cost\n\n{COST_START}\n| `make all` | 12 min |\n{COST_END}"
                      "\n\n## Code\n")
    # what the audit compares: the article without its cost and revision
    stamped = costed.replace(REVISION, ", revision `0123456789ab`")
    assert without_measured(stamped) == without_measured(article) == (
        f"# A{REVISION}\n\n## Computational cost\n\n{COST_START}{COST_END}\n\n## Code\n")
    with pytest.raises(artefacts.ArtefactError, match="has no cost markers"):
        with_cost("# A\n", "x")


def test_the_article_s_figures_are_found_by_their_flat_names(tmp_path):
    """figures/best_fig5.png in the article is results/figures/best/fig5.png;
    a figure the tree lacks is named in one line."""
    from pqrep.docs import article_figures
    (tmp_path / "results" / "figures" / "best").mkdir(parents=True)
    for name in ("fig4.png", "best/fig5.png"):
        (tmp_path / "results" / "figures" / name).write_bytes(b"png")
    text = "![a](figures/fig4.png)\n\n![b](figures/best_fig5.png)\n\n![c](figures/fig4.png)\n"
    assert article_figures(tmp_path / "results", text) == [
        (tmp_path / "results" / "figures" / "fig4.png", "fig4.png"),
        (tmp_path / "results" / "figures" / "best" / "fig5.png", "best_fig5.png")]
    with pytest.raises(artefacts.ArtefactError, match="the article's figure fig9.png is missing"):
        article_figures(tmp_path / "results", "![d](figures/fig9.png)\n")


def test_the_article_names_the_revision_of_the_code_that_made_its_tree(tmp_path):
    """make docs fills the article's revision marker from the tree's manifest;
    a tree made outside a git checkout names none."""
    from pqrep.docs import REVISION, with_revision
    text = f"in this repository{REVISION}. Two commands"
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    named = with_revision(text, {"git": {"revision": head, "dirty": False}}, ROOT)
    assert re.fullmatch(r"in this repository, revision `[0-9a-f]{12}`\. Two commands", named)
    assert with_revision(text, {"git": {"revision": None}}, ROOT) == "in this repository. Two commands"
    assert "uncommitted" in with_revision(text, {"git": {"revision": head, "dirty": True}}, ROOT)


def test_the_task_wins_count_the_standard_tasks_and_name_the_robot_apart():
    """Claims 12 and 13 count the standard tasks only; the paper's robot,
    which their rule reports beside, is named apart."""
    frame = pd.DataFrame({"task": ["robot (paper)", "robot (paper)", "taxi", "cliffwalking"],
                          "regime": ["directed", "self", "directed", "directed"],
                          "per_episode": [True, False, True, False], "per_backup": [True, False, False, False],
                          "best_by_episode": ["dyna_q"] * 4, "best_episode": [10.0] * 4, "pq_episode": [20.0] * 4,
                          "best_by_backups": ["q"] * 4, "best_backups": [5.0] * 4, "pq_backups": [9.0] * 4})
    wins = writeup.task_wins(frame)
    assert (wins[12]["wins"], wins[12]["cases"], wins[12]["won"], wins[12]["robot_won"]) == (
        1, 2, ["taxi directed"], ["directed"])
    assert (wins[13]["wins"], wins[13]["cases"], wins[13]["won"], wins[13]["robot_won"]) == (0, 2, [], ["directed"])


def test_the_docs_copy_shows_the_figures_drawn_against_cpu_seconds():
    """The workflow's article links them (its bytes repeat); docs/article.md
    and its PDF show them."""
    from pqrep.docs import with_cpu_figures
    text = f"a\n\n{writeup.CPU_FIGURE} [Claim 8: cost.](figures/compute_baselines.png)\n\n![b](figures/fig4.png)\n"
    assert with_cpu_figures(text) == "a\n\n![Claim 8: cost.](figures/compute_baselines.png)\n\n![b](figures/fig4.png)\n"


@pytest.mark.parametrize("s, shown", [
    (12.34, "12.3 s"), (59.94, "59.9 s"), (59.96, "1 min 00 s"), (572.0, "9 min 32 s"),
    (1499.6, "25 min 00 s"),  # rounded to the second before it is split, never "24 min 60 s"
    (3599.4, "59 min 59 s"), (3599.6, "1 h 00 min"), (3720.0, "1 h 02 min"), (7170.0, "2 h 00 min")])
def test_a_duration_is_rounded_to_its_unit_before_it_is_split(s, shown):
    from pqrep.formats import seconds
    assert seconds(s) == shown
