"""The written replication, rendered from results/: the article
(docs/article.md, the report's front page), docs/replication.md and the
README's summary, from the Jinja2 templates of workflow/templates/.  The
templates hold the prose, written by hand; every measured number in them
comes from a table through a small function here, and is shown by one of
the formats below (thousands separators, units, %), the only ones.
"""
import hashlib
import math
from pathlib import Path

import jinja2
import pandas as pd

from pqrep import artefacts, formats, printing, references
from pqrep.tasks import task as robot
from pqrep.judge import paper, statements
from pqrep.judge import tasks as task_judge
from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED
from pqrep.layout import PAPER
from pqrep.provenance import TIMING_FIGURES
from pqrep.measure.metrics import SEMI_OPTIMAL

RENDERED = {"article.md": "docs/article.md", "replication.md": "docs/replication.md",
            "readme.md": "README.md", "readme_figures.md": "README.md"}
COST = "cost.md"  # the commands' cost: rendered by `pqrep timed`, from results/benchmarks/

# the paper's general assumptions (its section 2.2), in its order and words
ASSUMPTIONS = {
    1: "Negative rewards are received only at the end of the failed learning episodes.",
    2: "For any non-terminal state (neither a failed nor a goal state), there exists at least one action "
       "for the robot to arrive at another non-failed state.",
    3: "State transitions and action rewarding policies are fixed, although the robot does not know them "
       "in advance.",
}

# the robot's task as the paper states it (section 3.1), from the code that builds it
TASK = {"d_max": robot.D_MAX, "theta_max": robot.THETA_MAX, "forward": robot.FORWARD_CM[:2], "turn": robot.TURN_DEG,
        "success_d": robot.SUCCESS_D, "success_theta": robot.SUCCESS_THETA, "reward": robot.REWARD_SUCCESS,
        "ground": robot.GROUND, "actions": robot.ACTIONS}

# how the workflow's article names a figure drawn against CPU seconds (varying from run to
# run, so not in its byte-stable HTML and PDF); `make docs` shows it in docs/article.md
CPU_FIGURE = "*A figure drawn against CPU seconds, linked rather than shown (CPU time varies from run to run):*"

PAPER_CLAIMS = sorted(paper.CLAIMS)  # the paper's claims (judge.paper)
STATEMENT_CLAIMS = sorted(statements.CLAIMS)  # the paper's other statements (judge.statements)


def templates_version(templates: Path) -> str:
    """A hash of every template's name and text."""
    h = hashlib.sha256()
    for path in sorted(Path(templates).rglob("*.j2")):
        h.update(f"{path.relative_to(templates)}\0".encode() + path.read_bytes())
    return h.hexdigest()[:16]


def environment(templates: Path) -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates)), undefined=jinja2.StrictUndefined,
                             keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True,
                             extensions=["jinja2.ext.do"])
    env.filters.update(formats.FILTERS)
    return env


def render(templates: Path, name: str, context: dict) -> str:
    """workflow/templates/<name>.j2 filled from `context` (see context)."""
    return environment(templates).get_template(f"{name}.j2").render(**context)


# --- the context: small functions from the tables ------------------------


def _records(frame: pd.DataFrame | None) -> list[dict]:
    if frame is None:
        return []
    return [{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}
            for r in frame.to_dict("records")]


def claims(frame: pd.DataFrame) -> dict[int, dict]:
    """claim id -> its row of claims.csv (the paper's words in one notation)."""
    return {int(r["id"]): {**r, "id": int(r["id"]), "claim": formats.notation(r["claim"]),
                           "measured": formats.notation(r["measured"] or "")} for r in _records(frame)}


def readings(frame: pd.DataFrame | None) -> dict[int, dict]:
    """claim id -> its row of readings_summary.csv: the counts of its own
    distinct readings, the verdict under this replication's default reading
    and how many readings consistent with the paper's text hold it."""
    columns = ("consistent readings", "consistent holds", "consistent partly", "default verdict")
    return {int(r["claim"]): {c: None for c in columns} | r for r in _records(frame)}


def task_wins(frame: pd.DataFrame | None) -> dict[int, dict]:
    """Claims 12 (per episode) and 13 (per backup): how many of the (task,
    regime) cases of the standard tasks PQ wins (the paper's robot, which
    the rule reports beside and does not count, apart), and the best learner
    of each case."""
    if frame is None or frame.empty:
        return {}
    out = {}
    robot = frame.task == task_judge.ROBOT
    standard = frame[~robot]
    for cid, won, best, at, pq_at in ((12, "per_episode", "best_by_episode", "best_episode", "pq_episode"),
                                      (13, "per_backup", "best_by_backups", "best_backups", "pq_backups")):
        wins = standard[won].astype(bool)
        out[cid] = {"wins": int(wins.sum()), "cases": len(standard),
                    "won": [f"{r.task} {r.regime}" for r in standard[wins].itertuples()],
                    "robot_won": [r.regime for r in frame[robot & frame[won].astype(bool)].itertuples()],
                    "best": [{"task": r.task, "regime": r.regime, "best": getattr(r, best),
                              "at": getattr(r, at), "pq": getattr(r, pq_at)} for r in frame.itertuples()]}
    return out


def tasks(frame: pd.DataFrame | None) -> list[dict]:
    """One row per task of tasks.csv: its diagnostics and why PQ may lose there."""
    if frame is None:
        return []
    first = frame.drop_duplicates("task")
    return [{**r, "negative": r["positive_share"] == 0, "stochastic": bool(r["stochastic"]),
             "misleading": r["misleading_share"] is not None and r["misleading_share"] > task_judge.MISLEADING}
            for r in _records(first)]


def scale(frame: pd.DataFrame | None, algo: str = "pq") -> dict | None:
    """A learner's rows of the scale table, smallest grid first, and its exponents."""
    if frame is None:
        return None
    mine = frame[frame.algo == algo].sort_values("states")
    if mine.empty:
        return None
    rows = _records(mine)
    return {"rows": rows, "cpu_exponent": rows[0]["cpu_exponent"], "memory_exponent": rows[0]["memory_exponent"]}


def deviations(shares: pd.DataFrame | None, decisions: dict, stated: dict) -> list[dict]:
    """The article's table of deviations: per decision of the reading search,
    its options (the first is this replication's default), whether the paper's
    text states it, and per claim how far its options move the share of
    readings under which the claim holds (the highest less the lowest)."""
    if shares is None or not decisions:
        return []
    out = []
    for d, options in decisions.items():
        mine = shares[shares.decision == d]
        moves = {}
        for cid, g in mine.groupby("claim"):
            moves[int(cid)] = float(g.holds.max() - g.holds.min()) if len(g) > 1 else 0.0
        out.append({"decision": d, "options": list(options), "default": list(options)[0],
                    "stated": stated.get(d, []), "moves": moves})
    return out


class Summary:
    """summary.csv as the templates ask it: `stat(regime, algo, metric,
    episode)` -> {mean, ci_low, ci_high, n} (None when absent), and the
    checkpoints where one learner's mean is at least another's."""

    def __init__(self, frame: pd.DataFrame):
        self.frame = frame
        self.rows = {(r.variant, r.regime, r.algo, r.metric, int(r.episode)): r._asdict()
                     for r in frame.itertuples(index=False)}
        self.checkpoints = sorted({k[4] for k in self.rows if k[0] == PAPER})
        self.read = set()  # the keys the templates asked for: the rows the prose cites

    def stat(self, regime: str, algo: str, metric: str, episode: int, variant: str = PAPER) -> dict | None:
        key = (variant, regime, algo, metric, int(episode))
        if key in self.rows:
            self.read.add(key)
        return self.rows.get(key)

    def cited(self) -> pd.DataFrame:
        """The rows of summary.csv the templates read, in its order (docs/results/summary_cited.csv)."""
        keys = list(zip(self.frame.variant, self.frame.regime, self.frame.algo, self.frame.metric,
                        self.frame.episode.astype(int)))
        return self.frame[[k in self.read for k in keys]].reset_index(drop=True)

    def ahead(self, regime: str, first: str, second: str, metric: str) -> list[int]:
        """The checkpoints where `first`'s mean is above `second`'s."""
        out = []
        for e in self.checkpoints:
            a, b = self.stat(regime, first, metric, e), self.stat(regime, second, metric, e)
            if a and b and a["mean"] > b["mean"]:
                out.append(e)
        return out


class Diagnosis:
    """diagnosis.csv, both_learned.csv and diagnosis_outside.csv as the
    templates ask them (each None when the config made none)."""

    def __init__(self, table: pd.DataFrame | None, both: pd.DataFrame | None, outside: pd.DataFrame | None):
        self.table, self.both_table = table, both
        self.outside = _records(outside)

    def __bool__(self):
        return self.table is not None and not self.table.empty

    def row(self, regime: str, algo: str, episode: int) -> dict | None:
        """One learner's row at a checkpoint: the episodes since the last one, their length and outcomes."""
        t = self.table[(self.table.regime == regime) & (self.table.algo == algo) & (self.table.episode == episode)]
        return _records(t)[0] if len(t) else None

    def both(self, regime: str, episode: int) -> dict | None:
        if self.both_table is None:
            return None
        t = self.both_table[(self.both_table.regime == regime) & (self.both_table.episode == episode)]
        return _records(t)[0] if len(t) else None

    def reaching(self, low: float) -> list[dict]:
        """The variants outside the paper's text whose Q(λ) learned at least `low` of the states."""
        return [r for r in self.outside[1:] if r["learned_share"] is not None and r["learned_share"] >= low]

    def best_outside(self) -> dict | None:
        """The variant outside the paper's text whose Q(λ) learned the most."""
        rows = [r for r in self.outside[1:] if r["learned_share"] is not None]
        return max(rows, key=lambda r: r["learned_share"]) if rows else None


class Readings:
    """readings.csv and readings_shares.csv as the templates ask them."""

    def __init__(self, table: pd.DataFrame | None, shares: pd.DataFrame | None):
        self.table, self.shares = table, shares

    def __bool__(self):
        return self.table is not None

    def lower_than_default(self, cid: int) -> tuple[int, int] | None:
        """How many of the claim's readings have a statistic below the default
        reading's (for claims 3 and 5: a lower value error), of how many."""
        rows = self.table[self.table.claim == cid]
        default = rows[rows["default"].astype(bool)].statistic
        if default.empty or rows.statistic.isna().all():
            return None
        x = rows.statistic.dropna()
        return int((x < default.iloc[0]).sum()), len(x)

    def range(self, cid: int) -> tuple[float, float]:
        """The smallest and largest statistic of the claim over its readings."""
        x = self.table[self.table.claim == cid].statistic
        return float(x.min()), float(x.max())

    def count(self, cid: int, verdict: str, **options: str) -> int:
        """How many of the claim's readings (with these options) give `verdict`."""
        t = self.table[(self.table.claim == cid) & (self.table.verdict == verdict)]
        for d, o in options.items():
            t = t[t[d].astype(str) == str(o)]
        return len(t)

    def options(self, cid: int, verdict: str, decision: str) -> list[str]:
        """The options of `decision` among the claim's readings that give `verdict`."""
        t = self.table[(self.table.claim == cid) & (self.table.verdict == verdict)]
        return [str(o) for o in dict.fromkeys(t[decision].dropna())]


def rule_thresholds() -> dict:
    """The numbers the paper's claims' rules turn on (pqrep.judge.paper)."""
    return {"most": paper.MOST, "half": paper.HALF, "pq_error": paper.PQ_ERROR,
            "qlambda_error": paper.QLAMBDA_ERROR, "directed_accuracy": paper.DIRECTED_ACCURACY,
            "directed_error": paper.DIRECTED_ERROR, "decrease_share": paper.DECREASE_SHARE,
            "min_learned": paper.MIN_LEARNED}


# the config the templates read (cfg.<key>...): the article's parameter, so
# that a change elsewhere in the config (a family it does not name) renders
# nothing again; tests/test_writeup.py checks the templates read no other key
TEMPLATE_CONFIG = ("gamma", "bootstrap", "learners", "maps", "regimes", "run", "task", "readings", "claims")
TEMPLATE_FAMILIES = ("beta", "noise", "scale")  # cfg.ablations.<family> the templates name


def template_config(cfg: dict) -> dict:
    """The part of the validated config `cfg` the templates and context() read."""
    families = cfg.get("ablations") or {}
    return {**{k: cfg[k] for k in TEMPLATE_CONFIG if k in cfg},
            "ablations": {f: families[f] for f in TEMPLATE_FAMILIES if f in families}}


def load_tables(paths: list[str]) -> dict[str, pd.DataFrame]:
    """The tables the templates read, by file name without .csv."""
    return {Path(p).stem: artefacts.load_csv(p) for p in paths}


def context(tables: dict[str, pd.DataFrame], cfg: dict, figure_paths: list[str] = ()) -> dict:
    """What the templates read: the claims, the reading counts, the tasks,
    the scale, the deviations, the config, the paper's assumptions and the
    references."""
    search = cfg.get("readings") or {}
    decisions = {**search.get("decisions", {}), **search.get("measures", {})}
    made = claims(tables["claims"])
    return {
        "cfg": cfg,
        "claims": made,
        "paper_claims": [made[c] for c in PAPER_CLAIMS if c in made],
        "statement_claims": [made[c] for c in STATEMENT_CLAIMS if c in made],
        "beyond_claims": [c for i, c in sorted(made.items()) if i not in PAPER_CLAIMS and i not in STATEMENT_CLAIMS],
        "diagnosis": Diagnosis(tables.get("diagnosis"), tables.get("both_learned"), tables.get("diagnosis_outside")),
        "more_seeds": _records(tables.get("claims_seeds")),
        "best_readings": _records(tables.get("readings_best")),
        "ablations": {name.removeprefix("ablation_"): _records(t) for name, t in tables.items()
                      if name.startswith("ablation_")},
        "readings": (counted := readings(tables.get("readings_summary"))),
        "consistent": any(r["consistent holds"] is not None for r in counted.values()),
        "search": Readings(tables.get("readings"), tables.get("readings_shares")),
        "summary": Summary(tables["summary"]),
        "task_wins": task_wins(tables.get("tasks_claims")),
        "tasks": tasks(tables.get("tasks")),
        "scale": scale(tables.get("scale_scale")),
        "deviations": deviations(tables.get("readings_shares"), decisions, search.get("stated", {})),
        "rule": rule_thresholds(),
        "assumptions": ASSUMPTIONS,
        "references": references.REFERENCES,
        "figures": {printing.flat(p).removesuffix(".png") for p in figure_paths},
        "stated": search.get("stated", {}),
        "task": TASK,
        "timing_figures": TIMING_FIGURES, "cpu_figure": CPU_FIGURE,
        "seeds": len(cfg["run"]["seeds"]),
        "semi_optimal": SEMI_OPTIMAL,
        "HOLDS": HOLDS, "PARTLY": PARTLY, "FAILS": FAILS, "UNMEASURED": UNMEASURED,
    }


def write(table_paths: list[str], cfg: dict, templates: Path, out: dict[str, Path],
          figure_paths: list[str] = ()) -> None:
    """Render the templates `out` names (article.md ...) into its paths;
    the article shows the figures of `figure_paths` that it names."""
    ctx = context(load_tables(table_paths), cfg, figure_paths)
    for name, path in out.items():
        if name == "cited.csv":
            continue
        if name.endswith(".html"):  # the report's front page: the Markdown's HTML, carrying its figures
            markdown = render(templates, name.replace(".html", ".md"), ctx)
            images = {link: printing.data_uri(p) for link, p in printing.figure_sources(figure_paths).items()
                      if link in markdown}
            artefacts.save_text(path, formats.html(markdown, images))
        else:
            artefacts.save_text(path, render(templates, name, ctx))
    if "cited.csv" in out:  # after every template has read its rows
        artefacts.save_csv(out["cited.csv"], ctx["summary"].cited())
