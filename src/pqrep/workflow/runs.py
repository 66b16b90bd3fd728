"""A learning run and what it depends on: the run's setting, from which runs
and ground truths are shared by content (docs/design.md, "One results tree").

A run whose setting (everything it depends on, its variant's name aside) an
earlier variant already has is that variant's run, computed once; its rows in
the tables still carry its own variant's name.  Ground truths are shared the
same way, by what they depend on."""
import json
from dataclasses import dataclass

from pqrep import layout
from pqrep.learners import registry

TEACHER = ("teacher", "teacher_error")  # the directed regime's teacher options; the self regime has none


@dataclass(frozen=True, order=True)
class Run:
    """One learning run: a learner in a regime with a seed, in a variant."""
    variant: str
    regime: str
    algo: str
    seed: int

    def path(self, ext: str = "npz") -> str:
        return layout.run_path(self.variant, self.regime, self.algo, self.seed, ext)

    @property
    def name(self) -> str:
        return f"{self.variant}/{self.regime}/{self.algo}/seed{self.seed}"


def run_spec(variant: dict, run: Run) -> dict:
    """Everything one learning run depends on: the learn rule's params, stored
    in the run's .npz, and what `pqrep audit` compares with the config."""
    fam = registry.family(run.algo)
    regime = variant["regimes"][run.regime]
    return {
        "variant": run.variant,
        "regime": run.regime,
        "algo": run.algo,
        "seed": int(run.seed),
        "task": variant["task"],
        "gamma": variant["gamma"],
        "learners": {fam: variant["learners"][fam]},
        "epsilon": regime["epsilon"],
        "explore": regime["explore"],
        **{k: regime[k] for k in TEACHER if k in regime},
        "episodes": variant["run"]["episodes"],
        "checkpoints": variant["run"]["checkpoints"],
    }


def declared_runs(variants: dict[str, dict]) -> list[Run]:
    return [Run(name, regime, algo, seed) for name, v in variants.items()
            for regime in v["run"]["regimes"] for algo in v["run"]["algos"] for seed in v["run"]["seeds"]]


def shared_by_content(variants: dict[str, dict], runs: list[Run]) -> dict[Run, Run]:
    """Each run -> the first run with the same setting (its variant's name aside)."""
    first, source = {}, {}
    for run in runs:
        spec = run_spec(variants[run.variant], run)
        key = json.dumps({k: v for k, v in spec.items() if k != "variant"}, sort_keys=True)
        source[run] = first.setdefault(key, run)
    return source


def truth_task(task: dict) -> dict:
    """What of a task its ground truth depends on: all but its start states."""
    return {k: v for k, v in task.items() if k != "start"}


def shared_truths(variants: dict[str, dict]) -> dict[str, str]:
    """Each variant -> the first variant with the same ground truth (task
    without its start states, gamma and the V* > 0 check: what the ground
    truth depends on; where an episode starts changes no value)."""
    first, out = {}, {}
    for name, v in variants.items():
        key = json.dumps([truth_task(v["task"]), v["gamma"], v["ground_truth"]["require_positive"]], sort_keys=True)
        out[name] = first.setdefault(key, name)
    return out
