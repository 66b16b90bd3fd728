"""The reading search's specification curves: each claim's statistic under
every reading, ranked, above the matrix of the options each reading takes."""
import textwrap

import numpy as np
from matplotlib.figure import Figure

from pqrep.judge.verdicts import COLOURS



def specification_figure(table, decisions, thresholds, titles, per_row=3):
    """SPEC 8's specification curves, one pair of panels per claim: above, the
    readings ranked by the statistic the verdict turns on, with their 95%
    intervals, coloured by verdict, and the paper's threshold (dashed); below,
    the options each reading takes (one row per option, grouped by
    decision), in the same order."""
    claims = sorted(table.claim.unique())
    option_rows = [(d, o) for d in decisions for o in dict.fromkeys(table[d])]
    n_rows = -(-len(claims) // per_row)
    matrix_height = 0.5 + 0.16 * len(option_rows)
    fig = Figure(figsize=(4.6 * per_row, n_rows * (2.4 + matrix_height) + 0.6))
    axes = fig.subplots(2 * n_rows, per_row, squeeze=False,
                        gridspec_kw={"height_ratios": [2.0, matrix_height] * n_rows})
    for c, cid in enumerate(claims):
        top, bottom = axes[2 * (c // per_row), c % per_row], axes[2 * (c // per_row) + 1, c % per_row]
        t = table[table.claim == cid].sort_values("statistic", kind="stable", na_position="last")
        x = np.arange(len(t))
        for verdict, color in COLOURS.items():
            m = (t.verdict == verdict).to_numpy()
            if m.any():
                top.vlines(x[m], t.low.to_numpy()[m], t.high.to_numpy()[m], color=color, alpha=0.3, lw=0.6)
                top.plot(x[m], t.statistic.to_numpy()[m], "o", ms=2, color=color, label=verdict)
        for y in thresholds.get(cid, []):
            top.axhline(y, color="black", lw=0.8, ls="--")
        top.set_xlim(-0.5, len(t) - 0.5)
        top.set_title("\n".join(textwrap.wrap(titles[cid], 60)), fontsize=7)
        top.grid(True, alpha=0.3)
        top.tick_params(labelsize=6, labelbottom=False)
        matrix = np.array([(t[d] == o).to_numpy() for d, o in option_rows], dtype=float)
        bottom.imshow(matrix, aspect="auto", cmap="Greys", interpolation="nearest",
                      extent=(-0.5, len(t) - 0.5, len(option_rows) - 0.5, -0.5), vmin=0, vmax=1)
        bottom.set_yticks(range(len(option_rows)))
        bottom.set_yticklabels([f"{d}: {o}" for d, o in option_rows], fontsize=5)
        bottom.set_xlabel("readings, ranked by the statistic", fontsize=6)
        bottom.tick_params(labelsize=5)
    for k in range(len(claims), n_rows * per_row):  # unused panels
        axes[2 * (k // per_row), k % per_row].set_visible(False)
        axes[2 * (k // per_row) + 1, k % per_row].set_visible(False)
    seen = {}
    for ax in axes[::2].flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(list(seen.values()), list(seen), loc="lower center", ncol=4, fontsize=7, frameon=False)
    fig.suptitle("Each claim under every reading of the paper's open choices (dashed: the paper's threshold)",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.35 / fig.get_figheight(), 1, 1))
    return fig
