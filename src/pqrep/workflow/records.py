"""One record per rule (docs/design.md, "A rule"): its inputs, its outputs
(paths from pqrep.layout), the output its provenance record is anchored on,
its stage, its log and benchmark, and how the report shows it.  The .smk
files take all of it from here (`R = PLAN.rules[name]`), and so do
Plan.targets(), Plan.artefacts() and the code versions: renaming an output
is one edit.  check() refuses at planning, in one line, a record whose stage
reads an output the record does not declare, or two records that declare
one path."""
import ast
import re
from collections.abc import Callable
from dataclasses import dataclass, field

from pqrep import layout
from pqrep.layout import PAPER
from pqrep.errors import Error
from pqrep.workflow import code_versions
from pqrep.workflow.stages import stage_function

STAGES = "pqrep.workflow.stages"
FIGURE_FILES = ("png", "pdf")  # a drawn figure's two files


class PlanError(Error):
    """A rule's record that does not hold together; the message names the rule."""


@dataclass(frozen=True)
class Record:
    """A rule: `stage` is "<module of pqrep.workflow.stages>.<function>" (None:
    a script); `outputs` name -> path or list of paths, templates with the
    rule's wildcards; `anchor` the output whose (first) path the job's
    provenance record is named after (None: no record); `job` the wildcards'
    part of its log and benchmark paths; `shown` output name -> how the
    report shows it (caption file under workflow/report/, category, ...);
    `target`: `snakemake` (rule all) asks for its outputs; `expand`: the
    wildcards of every job the plan asks for (a rule with wildcards)."""
    name: str
    stage: str | None
    outputs: dict[str, str | list[str]]
    inputs: dict[str, object] = field(default_factory=dict)
    anchor: str | None = "png"
    job: str | None = None
    log_name: str | None = None  # logs/<log_name>.log (default: the rule's name, then its job)
    shown: dict[str, dict] = field(default_factory=dict)
    target: bool = True
    expand: tuple[dict, ...] = ()

    @property
    def module(self) -> str:
        return f"{STAGES}.{self.stage.rsplit('.', 1)[0]}"

    @property
    def call(self) -> Callable:
        """The stage function, imported when a job first calls it."""
        return stage_function(self.module, self.stage.rsplit(".", 1)[1])

    @property
    def code(self) -> str:
        """The rule's code version: the hash of what its stage imports."""
        return code_versions.version(self.module)

    @property
    def prov(self) -> str | None:
        """The path of the job's provenance record (a template, with wildcards)."""
        return None if self.anchor is None else layout.provenance_path(self._anchor_path)

    @property
    def _anchor_path(self) -> str:
        first = self.outputs[self.anchor]
        return first if isinstance(first, str) else first[0]

    def anchored(self) -> list[str]:
        """The path each job's provenance record is named after, for every job the plan asks for."""
        return [self._anchor_path.format(**w) for w in self.expand] if self.expand else [self._anchor_path]

    @property
    def paths(self) -> dict[str, str | list[str]]:
        """The rule's outputs, its provenance record (`prov`) last."""
        return {**self.outputs, **({"prov": self.prov} if self.anchor else {})}

    @property
    def log(self) -> str:
        name = self.log_name or self.name
        return layout.log_path(f"{name}/{self.job}" if self.job else name)

    @property
    def benchmark(self) -> str:
        return layout.benchmark_path(self.name, self.job)

    def files(self, names: tuple[str, ...] | None = None) -> list[str]:
        """Every path of the outputs `names` (default: all, and the record),
        for every job the plan asks for."""
        out = []
        for name, paths in self.paths.items():
            if names is None or name in names:
                out += [paths] if isinstance(paths, str) else list(paths)
        if not self.expand:
            return out
        return [p.format(**w) for w in self.expand for p in out]


def figure(path_name: str) -> dict[str, str]:
    """png and pdf of a figure under results/figures/."""
    return {ext: layout.figure_path(f"{path_name}.{ext}") for ext in FIGURE_FILES}


def stage_reads(module: str, function: str) -> set[str] | None:
    """The attributes the stage function reads of its parameter `out` (the
    rule's outputs), read from its source; None when the module has no such
    function."""
    path = code_versions.module_file(module)
    tree = ast.parse(path.read_text(), str(path))
    found = [n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == function]
    if not found:
        return None
    fn = found[0]
    if "out" not in [a.arg for a in fn.args.args + fn.args.kwonlyargs]:
        return set()
    return {n.attr for n in ast.walk(fn)
            if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name) and n.value.id == "out"}


def check(records: dict[str, "Record"]) -> None:
    """PlanError, one line, when a stage reads an output its record lacks, an
    anchor names no output, or two records declare one path."""
    owner = {}
    for r in records.values():
        if r.anchor is not None and r.anchor not in r.outputs:
            raise PlanError(f"rule {r.name}: its provenance anchor {r.anchor!r} is none of its outputs "
                            f"({', '.join(r.outputs)})")
        if r.stage is not None:
            module, function = r.stage.rsplit(".", 1)
            reads = stage_reads(r.module, function)
            if reads is None:
                raise PlanError(f"rule {r.name}: its stage {r.stage}: no function {function} in "
                                f"{STAGES}.{module}")
            missing = sorted(reads - set(r.outputs))
            if missing:
                raise PlanError(f"rule {r.name}: its stage {r.stage} writes out.{missing[0]}, which the rule "
                                f"does not declare (its outputs: {', '.join(r.outputs)})")
        for path in r.files():
            if path in owner:
                raise PlanError(f"{path}: an output of rule {owner[path]} and of rule {r.name}")
            owner[path] = r.name


# --- the records of a plan -------------------------------------------------
PAPER_FIGURES = "Figures of the paper"
BEST = ["fig4", "fig5", "fig6a", "fig6b", "fig7", "fig8", "fig9", "fig10"]  # the best reading's figures
# ... of which the report shows the two the docs show: each report entry repeats
# its job's parameters (the whole reading plan), and eight made the report 2 MB larger
BEST_SHOWN = ["fig5", "fig9"]


def rule_name(family: str) -> str:
    """A family's name as part of a rule's name."""
    return re.sub(r"\W", "_", family)


def figure_labels(fig: str, title: str) -> dict:
    """The report lists figures by their labels, sorted as text: 04, 05, 06a, ... 10."""
    number = fig.removeprefix("fig")
    return {"figure": number.zfill(2 + number[-1].isalpha()), "caption": title}


def _shown(caption: str | None, category: str, labels: dict, subcategory: str | None = None) -> dict:
    """How the report shows an output: its caption file, category, labels."""
    how = {"category": category, "labels": labels}
    return how | ({"caption": caption} if caption else {}) | ({"subcategory": subcategory} if subcategory else {})


def of(plan: object) -> dict[str, Record]:
    """Every rule's record for `plan` (a pqrep.workflow.plan.Plan), in the
    order `snakemake` (rule all) asks for their outputs, checked."""
    tables, figures = layout.table_path, layout.figure_path
    truth = Record("ground_truth", "truth.ground_truth", {"truth": layout.truth_path("{variant}")}, anchor=None,
                   job="{variant}", target=False, expand=tuple({"variant": v} for v in plan.truths))
    run = {"variant": "{variant}", "regime": "{regime}", "algo": "{algo}", "seed": "{seed}"}
    learn = Record("learn", "learn.learn", {"run": layout.run_path(**run), "table": layout.run_path(**run, ext="csv")},
                   {"truth": lambda w: plan.truth_path(w.variant)}, anchor="run",
                   job="{variant}/{regime}/{algo}/seed{seed}", target=False,
                   expand=tuple({"variant": r.variant, "regime": r.regime, "algo": r.algo, "seed": r.seed}
                                for r in plan.computed))
    aggregate = Record("aggregate", "tables.aggregate_tables",
                       {"metrics": tables("metrics.csv"), "summary": tables("summary.csv")},
                       {"runs": [plan.source[r].path("csv") for r in plan.runs]}, anchor="metrics")
    # too large to embed in the report: its front page names them
    summary, metrics = aggregate.outputs["summary"], aggregate.outputs["metrics"]
    both = {"summary": summary, "metrics": metrics}
    out = [truth, learn, aggregate]
    for fig, (_, _, title) in plan.curves.items():
        out.append(Record(fig, "figures.curves", figure(fig), both, log_name=f"figures/{fig}",
                          shown={"png": _shown(f"{fig}.rst", PAPER_FIGURES, figure_labels(fig, title))}))
    for fig, (_, _, title) in plan.maps.items():
        out.append(Record(fig, "figures.maps", figure(fig),
                          {"truth": layout.truth_path(PAPER), "runs": plan.map_runs(fig)}, log_name=f"figures/{fig}",
                          shown={"png": _shown(f"{fig}.rst", PAPER_FIGURES, figure_labels(fig, title))}))
    out += _family_records(plan, both)
    tasks = None
    if plan.task_variants:
        tasks = Record("tasks", "tasks.tasks", {"table": tables("tasks.csv"), "claims": tables("tasks_claims.csv"),
                                                "md": tables("tasks.md")},
                       {"summary": summary, "truths": [plan.truth_path(v["variant"]) for v in plan.tasks_spec()]},
                       anchor="table", shown={"table": _shown("tasks.rst", "Study tasks", {"shows": "2 every task side by side"})})
        out += [tasks, Record("tasks_figures", "task_figures.tasks",
                              {**figure("tasks"), "why_png": figures("tasks_why.png"), "why_pdf": figures("tasks_why.pdf")},
                              {"summary": summary, "table": tasks.outputs["table"], "claims": tasks.outputs["claims"]},
                              log_name="figures/tasks",
                              shown={"png": _shown("tasks.rst", "Study tasks", {"shows": "1 return gap against episodes"}),
                                     "why_png": _shown("tasks.rst", "Study tasks", {"shows": "3 where PQ wins and why not"})})]
    readings = None
    if plan.reading_plan:
        readings = Record("readings", "readings.readings",
                          {"table": tables("readings.csv"), "summary": tables("readings_summary.csv"),
                           "md": tables("readings_summary.md"), "landing": tables("readings_landing.html"),
                           "shares": tables("readings_shares.csv"), "variants": tables("reading_variants.csv"),
                           "best": tables("readings_best.csv")},
                          {"summary": summary}, anchor="table",
                          shown={"summary": _shown("readings.rst", "Study readings", {"shows": "per claim: readings that hold"})})
        best = plan.best_reading_spec()
        out += [readings,
                Record("readings_figure", "reading_figures.readings", figure("readings"),
                       {"table": readings.outputs["table"]}, log_name="figures/readings",
                       shown={"png": _shown("readings.rst", "Study readings", {"shows": "specification curves"})}),
                Record("best_reading", "reading_figures.best_reading",
                       {"figures": [figures(f"best/{f}.png") for f in BEST_SHOWN],
                        "more": [figures(f"best/{f}.png") for f in BEST if f not in BEST_SHOWN],
                        "pdfs": [figures(f"best/{f}.pdf") for f in BEST], "name": figures("best/reading.txt")},
                       {**both, "table": readings.outputs["table"], "runs": sorted(set(best["runs"].values())),
                        "truths": sorted(set(best["truths"].values()))}, anchor="figures",
                       shown={"figures": [_shown(None, "Study readings", {"shows": f"best reading: {f}"})
                                          for f in BEST_SHOWN]}),
                Record("explorer", "explorer.explorer_page", {"page": layout.EXPLORER},
                       {"table": readings.outputs["table"], "variants": readings.outputs["variants"],
                        "summary": readings.outputs["summary"], "curves": summary}, anchor="page",
                       shown={"page": _shown("explorer.rst", "Study readings",
                                             {"shows": "the reading search, explorable"})})]
    out.append(Record("claims", "claims.claims",
                      {"csv": tables("claims.csv"), "md": tables("claims.md"), "html": tables("claims.html"),
                       "landing": tables("claims_landing.html")},
                      {"summary": summary, "tasks": [tasks.outputs["claims"]] if tasks else [],
                       "readings": [readings.outputs["summary"]] if readings else []}, anchor="csv",
                      shown={"csv": _shown("claims.rst", "Claims", {"table": "the same, as CSV"}),
                             "html": _shown("claims.rst", "Claims", {"table": "the paper's claims, with verdicts"})}))
    diagnosis = plan.diagnosis_spec()
    out.append(Record("diagnosis", "diagnosis.diagnosis",
                      {**figure("diagnosis"), "table": tables("diagnosis.csv"), "both": tables("both_learned.csv"),
                       "outside": tables("diagnosis_outside.csv"), "md": tables("diagnosis.md")},
                      {"summary": summary, "truth": layout.truth_path(PAPER),
                       "runs": [p for paths in diagnosis["runs"].values() for p in paths]},
                      anchor="table", log_name="figures/diagnosis",
                      shown={"png": _shown("diagnosis.rst", "Claims", {"table": "why Q(λ) learns so little"})}))
    if plan.more_seeds:
        out.append(Record("claims_seeds", "claims.more_seeds",
                          {"csv": tables("claims_seeds.csv"), "md": tables("claims_seeds.md")},
                          {"summary": summary, "claims": tables("claims.csv")}, anchor="csv"))
    # the written replication (workflow/rules/article.smk), from the tables it reads
    # ... and the figures it shows: every PNG figure the rules above draw
    drawn = sorted({p for r in out for v in r.outputs.values() for p in ([v] if isinstance(v, str) else v)
                    if p.endswith(".png") and p.startswith(layout.FIGURES) and "{" not in p})
    article = Record("article", "article.article",
                     {"article": layout.doc_path("article.md"), "html": layout.doc_path("article.html"),
                      "replication": layout.doc_path("replication.md"), "readme": layout.doc_path("readme.md"),
                      "readme_figures": layout.doc_path("readme_figures.md"),
                      "cited": layout.table_path("summary_cited.csv")},
                     {"tables": plan.written_tables(), "figures": drawn}, anchor="article",
                     shown={"html": _shown("article.rst", "Article", {"shows": "the replication written out"})})
    out += [article, Record("article_pdf", "article.article_pdf", {"pdf": layout.ARTICLE_PDF},
                            {"markdown": article.outputs["article"], "figures": drawn}, anchor="pdf")]
    made = [r for r in out if r.anchor]
    manifest = Record("manifest", "manifest.manifest", {"manifest": layout.MANIFEST},
                      {"prov": [layout.provenance_path(p) for r in made for p in r.anchored()],
                       "truth": truth.files()}, anchor=None)
    audit = Record("audit", None, {"report": layout.AUDIT}, {"manifest": layout.MANIFEST}, anchor=None, target=False)
    records = {r.name: r for r in [*out, manifest, audit]}
    check(records)
    return records


def _family_records(plan: object, both: dict) -> list[Record]:
    """Each drawn family's comparison figures and table, and its sweep and
    scale figures when it sweeps one parameter or changes the resolution."""
    tables, figures = layout.table_path, layout.figure_path

    def shown(family, caption, shows):  # in the report, each family sits under its study
        return _shown(caption, f"Study {plan.families[family].study}", {"shows": shows}, family)

    out = []
    for f in plan.drawn:
        out.append(Record(f"ablation_{rule_name(f)}", "figures.ablation",
                          {**figure(f"ablation_{f}"), "table": tables(f"ablation_{f}.csv"),
                           "compute_png": figures(f"compute_{f}.png"), "compute_pdf": figures(f"compute_{f}.pdf")},
                          both, log_name=f"figures/ablation_{f}",
                          shown={"png": shown(f, "ablation.rst", "1 metrics against episodes"),
                                 "table": shown(f, "ablation_table.rst", "5 table at the last checkpoint"),
                                 "compute_png": shown(f, "compute.rst", "2 value error against steps, backups, CPU seconds")}))
    for f in plan.sweeps:
        out.append(Record(f"sweep_{rule_name(f)}", "figures.sweep", figure(f"sweep_{f}"), {"summary": both["summary"]},
                          log_name=f"figures/sweep_{f}",
                          shown={"png": shown(f, "sweep.rst", "3 final metrics against the swept value")}))
    for f in plan.scales:
        out.append(Record(f"scale_{rule_name(f)}", "figures.scale",
                          {**figure(f"scale_{f}"), "table": tables(f"scale_{f}.csv")}, {"summary": both["summary"]},
                          log_name=f"figures/scale_{f}",
                          shown={"png": shown(f, "scale.rst", "4 cost against the number of states"),
                                 "table": shown(f, "scale_table.rst", "6 scale table")}))
    return out
