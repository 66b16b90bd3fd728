"""One record per metric of a run's table (pqrep.measure.metrics.METRICS):
its words in the figures, whether it is drawn in percent, and whether the
summary takes it over the learned states.  The figures, the summary and the
claims read them here.  Kept apart from metrics.py, whose names and order
they follow (tests/test_metrics.py checks them): the learn jobs import
metrics.py, so rewording a figure there would rerun every learning run."""
from dataclasses import dataclass

from pqrep.measure.metrics import SEMI_OPTIMAL


@dataclass(frozen=True)
class Metric:
    title: str  # a panel's title
    label: str  # an axis' label
    percent: bool = True  # a share or a relative error: drawn in percent, its axis from 0
    over_learned: bool = False  # taken over the learned states (counted only where enough are: aggregate.MIN_LEARNED)
    short: str | None = None  # its word beside another metric in a legend (None: its name)


# by name, in the order of metrics.METRICS
RECORDS = {
    "pct_learned": Metric("states learned", "states learned (%)"),
    "value_error": Metric("value error", "averaged value error (%)", over_learned=True),
    "value_error_all": Metric("value error, all states", "averaged value error, all states (%)"),
    "acc_optimal": Metric("optimal accuracy", "prediction accuracy (%)", over_learned=True, short="optimal"),
    "acc_semi": Metric("semi-optimal accuracy", "prediction accuracy (%)", over_learned=True, short="semi-optimal"),
    # no axis label in words yet: the figures show the name
    "value_error_v": Metric("value error of V", "value_error_v", over_learned=True),
    "value_error_greedy": Metric("value error at the greedy action", "value_error_greedy", over_learned=True),
    "return_gap": Metric("greedy return below the optimum", "greedy return below the optimum (%)"),
    "acc_semi_at_least": Metric(f"semi-optimal accuracy (≥ {SEMI_OPTIMAL:.0%})", "prediction accuracy (%)",
                                over_learned=True),
    "value_error_signed": Metric("signed value error", "signed value error (%)", over_learned=True),
    "above_optimum": Metric("pairs above their optimum", "pairs above their optimum (%)"),
    "failed_positive": Metric("failing pairs promoted above 0", "failing pairs above 0 (%)"),
    "failed_negative": Metric("failing pairs learned below 0", "failing pairs below 0 (%)"),
    "map_error": Metric("map error (gray levels)", "map error (% of the gray levels)"),
}
