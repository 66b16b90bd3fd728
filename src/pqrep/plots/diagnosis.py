"""The diagnosis figure (docs/method.md, "Diagnosis"): per learner and regime,
against episodes, how long an episode lasts, how episodes end, and the
shares of the states visited and learned."""
import pandas as pd
from matplotlib.figure import Figure

from pqrep.plots.style import (METRIC_LABELS, REGIME_TITLES, learner_colour, learner_label, legend_below,
                               log2_episodes, subplots)

PANELS = (("episode_length", "mean episode length (steps)", False),
          ("success_share", "episodes ending in success (%)", True),
          ("failure_share", "episodes ending in failure (%)", True),
          ("visited_share", "states visited (%)", True),
          ("learned_share", METRIC_LABELS["pct_learned"], True))  # pct_learned's mean (measure.diagnosis)
DASHES = {"self": "-", "directed": "--"}


def diagnosis_figure(table: pd.DataFrame, title: str) -> Figure:
    """One panel per measure of PANELS; a line per (learner, regime): colour
    by learner, solid for self-learning, dashed for directed learning."""
    fig, axes = subplots(1, len(PANELS), figsize=(3.2 * len(PANELS), 3.4), squeeze=False)
    episodes = sorted(table.episode.unique())
    for ax, (column, label, percent) in zip(axes[0], PANELS):
        for (regime, algo), g in table.groupby(["regime", "algo"], sort=False):
            y = g[column].to_numpy(dtype=float) * (100 if percent else 1)
            ax.plot(g.episode, y, DASHES.get(regime, ":"), marker="o", ms=3, color=learner_colour(algo, "0.3"),
                    label=f"{learner_label(algo)}, {REGIME_TITLES.get(regime, regime)}")
        log2_episodes(ax, ticks=episodes[::2])
        if column == "episode_length":
            ax.set_yscale("log")
        ax.set_title(label, fontsize=9)
        if percent:
            ax.set_ylim(-2, 102)
    legend_below(fig, axes, title)
    return fig
