"""The plan of a workflow, built once from the validated config: the
variants, every run a table reads and the run that computes it, the
families and what each draws, the figures of the paper, and each job's
parameters.  The .smk files write their rules' files and take from here
which jobs the config asks for (the values of their wildcards), the runs
each reads and its parameters; nothing is planned in them.

Runs are shared by content (pqrep.workflow.runs).  The paper's variant comes
first, then the families in the order the config files declare them.
"""
import functools
from collections.abc import Sequence
from dataclasses import dataclass, field

from pqrep import layout
from pqrep.judge import targets as paper_targets
from pqrep.judge.paper import PAPER_ALGOS
from pqrep.judge.tasks import ROBOT
from pqrep.layout import PAPER
from pqrep.learners import registry
from pqrep.learners.params import REGIMES, snapshot_episodes
from pqrep.tasks.task import make_grid, n_states
from pqrep.workflow import code_versions, config
from pqrep.workflow import readings as readings_spec
from pqrep.workflow.runs import Run, declared_runs, run_spec, shared_by_content, shared_truths

# The paper's figures (docs/method.md, "Figures"): the curves from the tables ...
CURVES = {
    "fig4": ("self", ["pct_learned"], "Figure 4. Learning efficiency by self-learning"),
    "fig5": ("self", ["value_error"], "Figure 5. Averaged value errors by self-learning"),
    "fig7": ("self", ["acc_optimal", "acc_semi"], "Figure 7. Prediction accuracy by self-learning"),
    "fig8": ("directed", ["pct_learned"], "Figure 8. Learning efficiency by directed-learning"),
    "fig9": ("directed", ["value_error"], "Figure 9. Averaged value errors by directed-learning"),
    "fig10": ("directed", ["acc_optimal", "acc_semi"], "Figure 10. Prediction accuracy by directed-learning"),
}
# ... and figure 6's value maps from the snapshots: rows ground truth, Q(lambda), PQ
MAP_TITLES = {"fig6a": ("self", "Figure 6(a). Self-learning"),
              "fig6b": ("directed", "Figure 6(b). Teacher-directed learning")}
MAP_ALGOS = PAPER_ALGOS[::-1]  # figure 6's rows below the ground truth: Q(λ), then PQ
LEARN_STAGE = "pqrep.workflow.stages.learn"  # the learn rule's stage
SIZE_KEYS = ("task.d_bin", "task.theta_bin")  # a scale family's variants change these
ROBOT_TASKS = "tasks_robot"  # the tasks study's family of every learner on the paper's robot
PAPER_ABLATIONS = ("beta", "switches")  # config/config.yaml's families, which the article reports


@dataclass(frozen=True)
class Family:
    """An ablation family: its variants (in declaration order) and study."""
    name: str
    study: str
    variants: tuple[str, ...]
    swept: str | None  # the one parameter every variant overrides, if any
    scales: bool  # a variant changes the resolution
    drawn: bool = True  # its comparison figures and table are made


@dataclass
class Plan:
    cfg: dict
    variants: dict[str, dict]
    runs: list[Run]  # every run a table reads, in order
    source: dict[Run, Run]  # each of those -> the run that computes it
    families: dict[str, Family] = field(default_factory=dict)
    truth_of: dict[str, str] = field(default_factory=dict)  # variant -> the variant whose ground truth it reads

    # --- runs -------------------------------------------------------------
    @property
    def computed(self) -> list[Run]:
        """The runs the workflow computes, each once."""
        return list(dict.fromkeys(self.source.values()))

    def run_spec(self, run: Run) -> dict:
        return run_spec(self.variants[run.variant], run)

    def computing(self, runs: Sequence[Run]) -> dict[str, list]:
        """The learn jobs that compute `runs` (each run's source), as the zipped
        lists of their wildcards (expand(rules.learn.output.run, zip, **...))."""
        sources = [self.source[r] for r in runs]
        return {"variant": [r.variant for r in sources], "regime": [r.regime for r in sources],
                "algo": [r.algo for r in sources], "seed": [r.seed for r in sources]}

    def learn_code(self, algo: str) -> str:
        """The learn rule's code version for `algo`: its stage and its learner's file."""
        if registry.shipped(algo):
            return code_versions.version(LEARN_STAGE, f"pqrep.learners.{registry.family(algo)}", declarations=False)
        return code_versions.version(LEARN_STAGE, files=(registry.source(algo),), declarations=False)

    @property
    def truths(self) -> list[str]:
        """The variants whose ground truth the workflow computes: those some
        computed run, the tasks table or figure 6 reads (shared by content too)."""
        needed = {self.truth_of[r.variant] for r in self.computed}
        needed |= {self.truth_of[v] for v in [*self.task_variants, PAPER]}
        return [v for v in self.variants if v in needed]

    def truth_path(self, variant: str) -> str:
        """The ground truth a variant's runs read."""
        return layout.truth_path(self.truth_of[variant])

    @functools.cached_property
    def episodes(self) -> dict[str, list[int]]:
        """variant -> the episodes every run of it keeps a snapshot at."""
        return {name: snapshot_episodes(v["run"]) for name, v in self.variants.items()}

    # --- the tables over seeds ------------------------------------------------
    @property
    def tabled(self) -> list[str]:
        """The variants some table reads, sorted as the summary is: each has
        tables of its own (rule variant_tables), read by the jobs that draw
        it, so that a new family reruns no job of another."""
        return sorted(self._runs_of)

    def runs_of(self, variant: str) -> list[Run]:
        """The runs of `variant` a table reads, in order."""
        return self._runs_of[variant]

    @functools.cached_property
    def _runs_of(self) -> dict[str, list[Run]]:
        out = {}
        for run in self.runs:
            out.setdefault(run.variant, []).append(run)
        return out

    def family_read(self, name: str) -> list[str]:
        """The variants a family's figures and tables read: its own and its reference's."""
        return sorted({v for v, _ in self.ablation_spec(name)["curves"]})

    @property
    def tasks_read(self) -> list[str]:
        return sorted({v["variant"] for v in self.tasks_spec()})

    @property
    def readings_read(self) -> list[str]:
        """The variants of every reading, and the paper's."""
        return sorted({PAPER} | {v for chosen in self.reading_plan["assignment"] for v in chosen.values()})

    @property
    def diagnosis_read(self) -> list[str]:
        return sorted({PAPER, *self.diagnosis_spec()["outside"]})

    @property
    def more_seeds_read(self) -> list[str]:
        return sorted({PAPER, self.more_seeds})

    # --- the paper's figures ----------------------------------------------
    @property
    def paper_run(self) -> dict:
        return self.variants[PAPER]["run"]

    @property
    def curves(self) -> dict[str, tuple]:
        return {f: c for f, c in CURVES.items() if c[0] in self.paper_run["regimes"]}

    @property
    def maps(self) -> dict[str, tuple]:
        """figure -> (regime, episode, title) of figure 6's maps this config draws."""
        m = self.cfg["maps"]
        return {f: (regime, m[f"{regime}_episode"], title) for f, (regime, title) in MAP_TITLES.items()
                if regime in self.paper_run["regimes"]}

    @property
    def map_algos(self) -> list[str]:
        return [a for a in MAP_ALGOS if a in self.paper_run["algos"]]

    @property
    def grid(self) -> tuple[int, int]:
        task = self.variants[PAPER]["task"]
        g = make_grid(task["d_bin"], task["theta_bin"])
        return g.n_d, g.n_theta

    def curve_spec(self, fig: str) -> dict:
        regime, metrics, title = CURVES[fig]
        algos = self.paper_run["algos"]
        return {"variant": PAPER, "regime": regime, "metrics": metrics, "title": title, "algos": algos,
                "n_seeds": len(self.paper_run["seeds"]),
                "marks": paper_targets.marks(fig, regime, algos, metrics, self.episodes[PAPER])}

    def map_runs(self, fig: str) -> list[Run]:
        """The runs figure `fig` maps (their snapshots at its episode)."""
        regime = self.maps[fig][0]
        return [Run(PAPER, regime, a, self.cfg["maps"]["seed"]) for a in self.map_algos]

    def map_spec(self, fig: str) -> dict:
        _, episode, title = self.maps[fig]
        n_d, n_theta = self.grid
        return {"episode": episode, "title": f"{title} in {episode:,} episodes, seed {self.cfg['maps']['seed']}",
                "labels": [registry.labels()[a] for a in self.map_algos], "n_d": n_d, "n_theta": n_theta}

    # --- families ---------------------------------------------------------
    def family_spec(self, name: str) -> dict:
        return self.cfg["ablations"][name]

    def ablation_spec(self, name: str) -> dict:
        """A family's curves: the paper's own runs of its learners (the reference:
        `reference:` if given, else those of its learners the paper variant
        runs, never another learner in their place), then every (variant, algo)
        of the family."""
        fam, spec = self.families[name], self.family_spec(name)
        run = self.variants[fam.variants[0]]["run"]
        paper_algos = self.paper_run["algos"]
        reference = spec.get("reference")
        if reference is None:
            reference = [a for a in run["algos"] if a in paper_algos]
        curves = [(PAPER, a) for a in reference] + [(n, a) for n in fam.variants for a in run["algos"]]
        regimes = [r for r in run["regimes"] if r in self.paper_run["regimes"]]
        return {"family": name, "curves": curves, "regimes": regimes,
                "metrics": spec["metrics"], "compute_metric": spec["compute_metric"],  # the schema's defaults filled in
                "title": f"Ablation {name}: {variant_list(fam.variants)}"
                         + (" beside the paper's settings" if reference else "")}

    def sweep_spec(self, name: str) -> dict:
        """(value, variant, algo) of the family's runs and of the paper's runs of
        the same learners: a sweep never joins two learners."""
        key = self.families[name].swept
        spec = self.ablation_spec(name)
        algos = self.variants[self.families[name].variants[0]]["run"]["algos"]
        points = []
        for variant, algo in (c for c in spec["curves"] if c[1] in algos):
            node = self.variants[variant]
            for k in key.split("."):
                node = node[k]
            points.append((node, variant, algo))
        return {"family": name, "parameter": key, "points": points, "regimes": spec["regimes"]}

    def scale_spec(self, name: str) -> dict:
        """(variant, algo, states) of the family's runs, its regimes, and what
        else its variants set besides the resolution (`also_differ`: then the
        fitted exponents are not of size alone, and the figure says so)."""
        names = self.families[name].variants
        points = [(n, a, self.states[n]) for n in names for a in self.variants[n]["run"]["algos"]]
        overrides = self.family_spec(name)["variants"].values()
        # ground_truth.* only checks the ground truth: it changes no run
        also = sorted({k for o in overrides for k in o if k not in SIZE_KEYS and not k.startswith("ground_truth.")})
        return {"family": name, "points": points, "regimes": self.variants[names[0]]["run"]["regimes"],
                "also_differ": also}

    @property
    def drawn(self) -> list[str]:
        """The families whose comparison figures and table are made."""
        return [f for f, fam in self.families.items() if fam.drawn]

    @property
    def sweeps(self) -> list[str]:
        return [f for f, fam in self.families.items() if fam.swept and fam.drawn]

    @property
    def scales(self) -> list[str]:
        return [f for f, fam in self.families.items() if fam.scales and fam.drawn]

    @functools.cached_property
    def states(self) -> dict[str, int]:
        """variant -> its number of states (the scale figures and claim 11)."""
        return {n: n_states(v["task"]) for n, v in self.variants.items()}

    # --- the claims ---------------------------------------------------------
    @property
    def claims(self) -> dict[int, dict]:
        """claim id -> what it compares (the config's `claims:`) and the family
        of its variants (the claims table's figure column)."""
        out = {}
        for cid, names in sorted(self.cfg["claims"].items()):
            first = names.get("variant") or (names.get("variants") or [None])[0]
            out[cid] = {**names, "family": self.variants[first]["family"] if first else "tasks"}
        return out

    # --- standard tasks ---------------------------------------------------
    @property
    def task_variants(self) -> list[str]:
        """The variants whose task is not the robot's, and the robot's own
        variant of the tasks study (family ROBOT_TASKS: every learner on it)."""
        return [n for n, v in self.variants.items()
                if not config.is_robot(v["task"]) or v["family"] == ROBOT_TASKS]

    def tasks_spec(self) -> list[dict]:
        """The tasks rule's variants, in the order of its truths: the paper's robot
        (the tasks study's robot variant when it has one) and every variant of
        another task, each with its label, task and PQ's beta (for the
        smoothness diagnostic)."""
        robot = [n for n in self.task_variants if self.variants[n]["family"] == ROBOT_TASKS]
        names = self.task_variants if robot else [PAPER, *self.task_variants]
        return [{"variant": n, "label": ROBOT if n in (PAPER, *robot) else n,
                 "task": self.variants[n]["task"], "beta": self.variants[n]["learners"]["pq"]["beta"]}
                for n in names]

    # --- more seeds and the diagnosis -------------------------------------------
    @property
    def more_seeds(self) -> str | None:
        """The variant whose seeds judge the paper variant's claims again (config `more_seeds`)."""
        return self.cfg.get("more_seeds")

    def diagnosis_runs(self) -> list[Run]:
        """The paper variant's runs of PQ and Q(λ), every seed and regime."""
        run = self.paper_run
        return [Run(PAPER, r, a, k) for r in run["regimes"] for a in PAPER_ALGOS if a in run["algos"]
                for k in run["seeds"]]

    def diagnosis_spec(self) -> dict:
        """What the diagnosis of claims 2 and 3 reads: the paper variant's runs
        of PQ and Q(λ) by (regime, algo), their seeds, the grid's states, and the
        variants of the families outside the paper's text."""
        run = self.paper_run
        algos = [a for a in PAPER_ALGOS if a in run["algos"]]
        runs = {f"{r}/{a}": [self.source[Run(PAPER, r, a, k)].path() for k in run["seeds"]]
                for r in run["regimes"] for a in algos}
        outside = [v for f, spec in self.cfg["ablations"].items() if spec["outside_text"]
                   for v in spec["variants"]]
        return {"runs": runs, "algos": algos, "regimes": list(run["regimes"]), "outside": outside,
                "states": self.states[PAPER]}

    # --- the reading search -------------------------------------------------
    @functools.cached_property
    def reading_plan(self) -> dict | None:
        if "readings" not in self.cfg:
            return None
        readings, assignment, _ = config.reading_plan(self.cfg)
        spec = self.cfg["readings"]
        return {"readings": readings, "assignment": assignment, "run_decisions": list(spec["decisions"]),
                "decisions": list(spec["decisions"]) + list(spec.get("measures", {})),
                "measures": spec.get("measures", {}), "states": self.states[PAPER],
                "stated": spec.get("stated", {}),
                "default": {d: options[0] for d, options in readings_spec.options(spec).items()}}

    def best_reading_spec(self) -> dict:
        """What best_reading reads: every reading and its settings (the best is
        known only once the readings are judged), what it draws and the paths
        of the runs and ground truths it may draw from."""
        plan, seed = self.reading_plan, self.cfg["maps"]["seed"]
        runs = {f"{r.variant}/{r.regime}/{r.algo}": self.source[r].path() for r in self._reading_candidates()}
        truths = {v: self.truth_path(v) for chosen in plan["assignment"] for v in chosen.values()}
        read = {k: plan[k] for k in ("readings", "assignment", "decisions", "measures")}
        return {**read, "curves": self.curves, "maps": self.maps, "map_algos": list(MAP_ALGOS), "seed": seed,
                "n_seeds": len(self.paper_run["seeds"]), "grid": list(self.grid),
                "runs": dict(sorted(runs.items())), "truths": dict(sorted(truths.items()))}

    def best_reading_runs(self) -> list[Run]:
        """The seed-`maps.seed` runs of every reading's settings (the best one is
        known only once the readings are judged), each once."""
        by_source = {self.source[run].path(): run for run in self._reading_candidates()}
        return [by_source[p] for p in sorted(by_source)]

    def _reading_candidates(self):
        """Every reading's seed-`maps.seed` run of each learner and regime."""
        seed = self.cfg["maps"]["seed"]
        return (Run(v, r, a, seed) for chosen in self.reading_plan["assignment"] for a, v in chosen.items()
                for r in self.paper_run["regimes"])

    def best_reading_truths(self) -> list[str]:
        """The variants whose ground truths the best reading's maps may read."""
        return sorted({self.truth_of[v] for chosen in self.reading_plan["assignment"] for v in chosen.values()})

    # --- the written replication (workflow/rules/article.smk) ---------------
    @property
    def paper_ablations(self) -> list[str]:
        """The paper's own ablations (config/config.yaml's families) the config draws."""
        return [f for f in PAPER_ABLATIONS if f in self.drawn]

    def written_tables(self) -> list[str]:
        """The tables the article's templates read."""
        out = [layout.table_path(n) for n in ("claims.csv", "summary.csv", "diagnosis.csv", "both_learned.csv",
                                               "diagnosis_outside.csv")]
        if self.more_seeds:
            out.append(layout.table_path("claims_seeds.csv"))
        if self.reading_plan:
            out += [layout.table_path(n) for n in ("readings.csv", "readings_summary.csv", "readings_shares.csv",
                                                   "readings_best.csv")]
        if self.task_variants:
            out += [layout.table_path(n) for n in ("tasks.csv", "tasks_claims.csv")]
        # the paper's own ablations (config/config.yaml's families), when drawn
        out += [layout.table_path(f"ablation_{f}.csv") for f in self.paper_ablations]
        return out + [layout.table_path(f"scale_{f}.csv") for f in self.scales]


def variant_list(names: Sequence[str], most: int = 6) -> str:
    """A title's list of variants; a sweep's hundred would run off the figure."""
    if len(names) <= most:
        return ", ".join(names)
    return f"{len(names)} variants, {', '.join(names[:2])} ... {names[-1]}"


def _swept(spec: dict) -> str | None:
    keys = {tuple(o) for o in spec["variants"].values()}
    return keys.pop()[0] if len(keys) == 1 and len(next(iter(keys))) == 1 else None


def _changes_resolution(spec: dict) -> bool:
    return any(k in SIZE_KEYS for o in spec["variants"].values() for k in o)


def build(cfg: dict) -> Plan:
    """The plan of a validated config (config.load)."""
    variants = config.variants(cfg)
    runs = declared_runs(variants)
    families = {name: Family(name, spec.get("study", name), tuple(spec["variants"]), _swept(spec),
                             _changes_resolution(spec), spec["figures"])  # the schema's default: true
                for name, spec in cfg["ablations"].items()}
    return Plan(cfg, variants, runs, shared_by_content(variants, runs), families, shared_truths(variants))


def wildcards() -> dict[str, str]:
    """The rules' wildcard constraints (the learners known once the config has
    added its learner_files)."""
    return {
        "variant": r"[A-Za-z0-9][A-Za-z0-9_.+-]*",
        "regime": "|".join(REGIMES),
        "algo": "|".join(registry.algos()),
        "seed": r"\d+",
    }
