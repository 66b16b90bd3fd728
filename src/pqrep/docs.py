"""`pqrep docs`: the repository's copies of what `make all` measured and
wrote, so that no number in the README or docs/ can drift from the results.

    pqrep docs [RESULTS] [--docs DOCS] [--readme README.md]

copies the figures the docs show into docs/figures/, the tables they cite
into docs/results/, the written replication (results/docs/, rendered by the
workflow's `article` rule) to docs/article.md, docs/replication.md and the
README's findings between its two markers, and the commands' cost
(results/benchmarks/cost.md, from `pqrep timed`) to docs/cost.md.  Each of
docs/results/ and docs/figures/ gets a README.md naming the git revision and
the config files that produced it.  It reads results/ and writes nothing
there.

It refuses, with one line, a tree that some shipped study did not make: the
tables of results/ follow the last command, so after `make replicate` they
hold the paper's six claims alone, and copying them would write a six-claim
README.  Refusing here is one check in one place; making the narrower
command leave the wider tables alone would make every table depend on which
studies ran before.
"""
import json
import re
import shutil
import subprocess
from pathlib import Path

from pqrep import artefacts, layout

# results/figures/<name> -> docs/figures/<flat name>
FIGURES = {f"{f}.png": f"{f}.png" for f in
           ["fig4", "fig5", "fig6a", "fig6b", "fig7", "fig8", "fig9", "fig10", "ablation_beta",
            "ablation_switches", "ablation_baselines", "compute_baselines", "sweep_noise",
            "ablation_continuous", "scale_scale", "tasks", "tasks_why", "readings", "diagnosis",
            "ablation_convergence", "ablation_teacher", "ablation_qlambda_diagnosis", "sweep_beta"]}
FIGURES |= {"best/fig5.png": "best_fig5.png", "best/fig9.png": "best_fig9.png"}
TABLES = ["summary_cited.csv", "claims_inputs.csv", "claims.csv", "claims.md", "readings_summary.csv", "readings_summary.md", "readings_shares.csv",
          "tasks.md", "tasks_claims.csv", "reading_variants.csv", "readings_best.csv", "claims_seeds.csv",
          "claims_seeds.md", "diagnosis.csv", "both_learned.csv", "diagnosis_outside.csv", "diagnosis.md",
          "ablation_beta.csv", "ablation_switches.csv",
          # the rest of what the article's templates read (summary_cited.csv: its rows of summary.csv)
          "readings.csv", "tasks.csv", "scale_scale.csv"]
FINGERPRINTS = "fingerprints.csv"  # docs/results/: what a rerun must reproduce, by fingerprint
START, END = "<!-- findings: written by `make all`, copied by `make docs` -->", "<!-- end of findings -->"
FIGURES_START, FIGURES_END = "<!-- figures: written by `make all`, copied by `make docs` -->", "<!-- end of figures -->"
# the article's cost section, between these lines, becomes the measured cost (results/benchmarks/cost_inline.md)
COST_START, COST_END = "<!-- cost: make docs writes the measured cost here -->", "<!-- end of cost -->"
ARTICLE_FIGURE = re.compile(r"\]\(figures/([^)]+\.png)\)")  # shown, or linked
SHIPPED = ["config/config.yaml", "config/studies/beyond.yaml", "config/studies/readings.yaml",
           "config/studies/statements.yaml", "config/studies/tasks.yaml"]  # what `make all` runs


def write_readme(readme: Path, findings: str, start: str = START, end: str = END, what: str = "findings") -> None:
    """The README with `findings` between its two markers (`start`, `end`)."""
    text = readme.read_text()
    if text.count(start) != 1 or text.count(end) != 1:
        raise artefacts.ArtefactError(f"{readme}: has no {what} markers ({start} ... {end})")
    head, rest = text.split(start, 1)
    _, tail = rest.split(end, 1)
    artefacts.save_text(readme, f"{head}{start}\n{findings}{end}{tail}")


def between(text: str, start: str = START, end: str = END) -> str | None:
    """What write_readme wrote between the markers (None without them)."""
    if text.count(start) != 1 or text.count(end) != 1:
        return None
    return text.split(start + "\n", 1)[1].split(end, 1)[0] if start + "\n" in text else None


def config_files(manifest: dict) -> list[str]:
    """The config files that made a tree, from the checkout's root on
    (config/...), wherever that checkout was."""
    out = []
    for f in manifest["config_files"]:
        parts = Path(f).parts
        roots = [k for k, part in enumerate(parts) if part == "config"]
        out.append("/".join(parts[roots[-1]:]) if roots else f)
    return list(dict.fromkeys(out))  # the default file may be named again


def refuse_partial(manifest: dict) -> None:
    """One line when a shipped study is missing from the tree."""
    made_by = config_files(manifest)
    missing = [f for f in SHIPPED if f not in made_by]
    if missing:
        raise artefacts.ArtefactError(
            f"results/ was made by {' '.join(made_by)} without {' '.join(missing)} "
            f"(the last command was narrower than `make all`): run `make all`, then `make docs`")


# what the results are made from: a commit that changes only tests or docs leaves them as they were
SOURCES = ["Snakefile", "pyproject.toml", "src", "workflow", "config", "profiles"]


def source_revision(repo: Path, revision: str | None) -> str:
    """The last commit at or before `revision` that changed what the results
    are made from (SOURCES): committing the copies `make docs` writes, a test
    or a hand-written page does not change it."""
    if not revision:
        return "unknown"
    p = subprocess.run(["git", "-C", str(repo), "log", "-1", "--format=%H", revision, "--", *SOURCES],
                       capture_output=True, text=True)
    return p.stdout.strip() or revision


def stamp(manifest: dict, repo: Path, what: str) -> str:
    """A folder's README.md: which revision and config files produced it."""
    git = manifest.get("git", {})
    rev = source_revision(repo, git.get("revision"))
    dirty = "; the checkout had uncommitted changes" if git.get("dirty") else ""
    files = "\n".join(f"- `{f}`" for f in config_files(manifest))
    overrides = manifest.get("config_overrides") or {}
    extra = f"\n\nwith `--config` {json.dumps(overrides, sort_keys=True)}" if overrides else ""
    return (f"# {what}\n\nCopied from `results/` by `make docs`. Produced by the sources of git revision "
            f"`{rev}` (the last commit that changed them{dirty}) from the config files\n\n{files}{extra}\n")


REVISION = "<!-- revision -->"  # where the article names the code's revision


def with_revision(article: str, manifest: dict, repo: Path) -> str:
    """The article naming the revision of the code that made its tree."""
    git = manifest.get("git", {})
    rev = source_revision(repo, git.get("revision"))
    dirty = " with uncommitted changes" if git.get("dirty") else ""
    return article.replace(REVISION, f", revision `{rev[:12]}`{dirty}" if rev != "unknown" else "")


def with_cpu_figures(article: str) -> str:
    """The figures drawn against CPU seconds, which the workflow's article
    links (its bytes repeat), shown in the docs' copy."""
    from pqrep.writeup import CPU_FIGURE
    return re.sub(re.escape(CPU_FIGURE) + r" (\[[^\]]*\]\(figures/[^)]+\))", r"!\1", article)


def with_cost(article: str, cost: str) -> str:
    """The article with the measured cost in its cost section."""
    if article.count(COST_START) != 1 or article.count(COST_END) != 1:
        raise artefacts.ArtefactError(f"docs/article.md: has no cost markers ({COST_START} ... {COST_END})")
    head, rest = article.split(COST_START, 1)
    _, tail = rest.split(COST_END, 1)
    return f"{head}{COST_START}\n{cost.strip()}\n{COST_END}{tail}"


def without_measured(article: str) -> str:
    """docs/article.md without what make docs writes in (the cost and the
    code's revision), as the workflow's article would give it."""
    if article.count(COST_START) == 1 and article.count(COST_END) == 1:
        head, rest = article.split(COST_START, 1)
        article = f"{head}{COST_START}{COST_END}{rest.split(COST_END, 1)[1]}"
    return re.sub(r", revision `[0-9a-f]{12}`(?: with uncommitted changes)?", REVISION, article)


def fingerprint_rows(manifest: dict) -> list[tuple[str, str]]:
    """(path, fingerprint) of each artefact a rerun of the same config must
    reproduce: every one of the manifest (a figure drawn against CPU seconds
    by its name alone) but the provenance records, which name their inputs'
    bytes, the article's HTML, which carries those figures, and its PDF,
    printed by the system's Chromium."""
    def kept(path):
        return not (path.startswith(f"{layout.RESULTS}/provenance/") or path == layout.ARTICLE_PDF
                    or path == layout.doc_path("article.html"))
    return [(p, a["fingerprint"]) for p, a in sorted(manifest["artefacts"].items()) if kept(p)]


def article_figures(results: Path, article: str) -> list[tuple[Path, str]]:
    """The figures the article shows: (results/figures/ path, flat name)."""
    figures = results / "figures"
    made = {p.relative_to(figures).as_posix().replace("/", "_"): p for p in sorted(figures.rglob("*.png"))}
    out = []
    for name in dict.fromkeys(ARTICLE_FIGURE.findall(article)):
        if name not in made:
            raise artefacts.ArtefactError(f"{results / 'figures'}: the article's figure {name} is missing "
                                          "(run `make all` first)")
        out.append((made[name], name))
    return out


def published(results: Path, docs: Path, article: str) -> list[tuple[Path, Path]]:
    """(results/ file, its copy in docs/) of every figure and table `make docs`
    publishes as it is (the article's figures, those FIGURES names, TABLES)."""
    shown = dict(FIGURES) | {str(p.relative_to(results / "figures")): flat
                             for p, flat in article_figures(results, article)}
    copies = [(results / "figures" / name, docs / "figures" / flat) for name, flat in shown.items()]
    return copies + [(results / "tables" / name, docs / "results" / name) for name in TABLES]


def make_docs(results: Path, docs: Path, readme: Path) -> list[str]:
    """Check, copy and write; returns the files written."""
    results, docs, readme = Path(results), Path(docs), Path(readme)
    repo = readme.resolve().parent
    manifest = json.loads(_read(results / "manifest.json"))
    refuse_partial(manifest)
    root = results.parent
    written = {root / layout.doc_path(name): docs / name for name in ("article.md", "replication.md")}
    article = _read(root / layout.doc_path("article.md"))
    copies = published(results, docs, article) + list(written.items())
    cost = root / layout.BENCHMARKS / "cost.md"
    if cost.is_file():
        copies.append((cost, docs / "cost.md"))
    findings = root / layout.doc_path("readme.md")
    figure_table = root / layout.doc_path("readme_figures.md")
    for source, _ in [*copies, (findings, None), (figure_table, None)]:
        if not source.is_file():
            raise artefacts.ArtefactError(f"{source}: missing (run `make all` first)")
    for source, target in copies:
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, target)
    artefacts.save_rows(docs / "results" / FINGERPRINTS, ("path", "fingerprint"), fingerprint_rows(manifest))
    for folder, what in (("results", "The tables the docs cite"), ("figures", "The figures the docs show")):
        artefacts.save_text(docs / folder / "README.md", stamp(manifest, repo, what))
    write_readme(readme, findings.read_text())
    write_readme(readme, figure_table.read_text(), FIGURES_START, FIGURES_END, "figures")
    cost_inline = root / layout.BENCHMARKS / "cost_inline.md"
    if cost_inline.is_file():
        article = with_cost(article, cost_inline.read_text())
    artefacts.save_text(docs / "article.md", with_cpu_figures(with_revision(article, manifest, repo)))
    from pqrep import printing
    pdf = docs / "article.pdf"
    printing.pdf(docs / "article.md", {f"figures/{target.name}": str(target)
                                       for _, target in copies if target.parent == docs / "figures"}, pdf)
    return [str(t) for _, t in copies] + [str(docs / "results" / FINGERPRINTS), str(docs / "results" / "README.md"),
                                          str(docs / "figures" / "README.md"),
                                          str(readme), str(pdf)]


def _read(path: Path) -> str:
    try:
        return path.read_text()
    except FileNotFoundError:
        raise artefacts.ArtefactError(f"{path}: missing (run `make all` first)") from None
