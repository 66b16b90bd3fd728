"""The reading search in a browser (results/explorer.html): one self-contained
page, Vega-Lite through Altair with its scripts inlined (docs/design.md, "The
reading search's page"), built from the search's tables alone.

Per decision a reader takes one option or any; each claim's counts and its
specification curve follow.  A claim's rows are its own readings: an empty
decision cell means the claim's statistic does not depend on that decision, so
the row matches every option of it.  Clicking a point shows that reading's
learning curves; each decision's share of the statistic's variance is drawn
beside its claim."""
from __future__ import annotations

import json
import math
import textwrap

import altair as alt
from matplotlib.colors import to_hex
import pandas as pd

from pqrep.judge import paper
from pqrep.judge.verdicts import COLOURS, FAILS, HOLDS, PARTLY, UNMEASURED, VERDICTS
from pqrep.plots.explorer_tables import (ALGOS, curve_marks, curves_data, paper_levels, readings_data,
                                        statistic_levels)
from pqrep.plots.style import learner_colour, learner_label

ANY = "any"
OPEN = "(the claim does not depend on it)"  # a decision a claim's row leaves empty
# the one control over which readings are shown: its option -> the rows it keeps
SHOWN = {"every reading": "true", "consistent with the paper's text": "datum.consistent == 1",
         "the default reading": "datum.default == 1"}
WIDTH, HEIGHT = 420, 170
PAPER_GREY = "#6e7781"  # the paper's own numbers; this replication's rules are black and dashed
# the shipped search's decisions in words (config/studies/readings.yaml); another is shown by its name
DECISION_WORDS = {"gamma": "discount (gamma)", "alpha": "learning rate (alpha)", "beta": "PQ's distance factor (beta)",
                  "explore": "exploration", "start": "start states", "trace": "Q(λ)'s trace", "lambda": "Q(λ)'s λ",
                  "error": "value error's formula"}


def named_csv(name: str, frame: pd.DataFrame, numbers: list[str]) -> tuple[alt.NamedData, str]:
    """A table inlined once as CSV (a third of JSON's size) under `name` (the
    page's `datasets`), its columns parsed as numbers or kept as text: the
    reference the views share, and the text."""
    text = frame.to_csv(index=False, float_format="%.6g", lineterminator="\n")
    parse = {c: "number" if c in numbers else "string" for c in frame.columns}
    return alt.NamedData(name=name, format=alt.DataFormat(type="csv", parse=parse)), text


def choices(options: dict) -> tuple[list, str]:
    """The page's controls: per decision one option or any, and which readings
    are shown; with the filter they make (an empty cell matches any option)."""
    params, tests = [], []
    for d, opts in options.items():
        name = f"choose_{d}"
        params.append(alt.param(name=name, value=ANY,
                                bind=alt.binding_select(options=[ANY, *opts], name=f"{DECISION_WORDS.get(d, d)} ",
                                                        element="#controls")))
        cell = f"datum[{json.dumps(d)}]"  # an empty cell (read as null) matches every option
        tests.append(f"({name} == {json.dumps(ANY)} || !{cell} || {cell} == {name})")
    shown = list(SHOWN)
    params.append(alt.param(name="shown", value=shown[0],
                            bind=alt.binding_select(options=shown, name="readings shown ",
                                                    element="#controls")))
    tests.append("(" + " || ".join(f"(shown == {json.dumps(k)} && {v})" for k, v in SHOWN.items()) + ")")
    return params, " && ".join(tests)


def counts_view(data: alt.NamedData, chosen: str, cid: int) -> alt.Chart:
    """One line of words above the curve: the claim's readings under the choice, by verdict."""
    sums = {HOLDS: "holds", PARTLY: "partly", FAILS: "fails", UNMEASURED: "unmeasured"}
    chart = alt.Chart(data).transform_filter(chosen).transform_filter(f"datum.claim == {cid}")
    for verdict, field in sums.items():
        chart = chart.transform_calculate(**{field: f"datum.verdict == '{verdict}' ? 1 : 0"})
    label = (f"'claim {cid}: of ' + format(datum.n, ',') + ' readings, holds under ' + format(datum.holds, ',')"
             " + ', partly ' + format(datum.partly, ',') + ', does not hold ' + format(datum.fails, ',')"
             " + (datum.unmeasured > 0 ? ', not measured ' + format(datum.unmeasured, ',') : '')")
    return (chart.transform_aggregate(n="count()", **{f: f"sum({f})" for f in sums.values()})
            .transform_calculate(label=label)
            .mark_text(align="left", baseline="bottom", fontSize=11, fontWeight="bold", x=0, y=-6)
            .encode(text="label:N").properties(name="counts"))


def curve_view(data: alt.NamedData, levels: alt.NamedData, paper_numbers: alt.NamedData, chosen: str, cid: int,
               words: str, decisions: list) -> alt.LayerChart:
    """Claim `cid`'s specification curve: its readings under the choice, ranked by
    the statistic, with their 95% intervals, coloured by verdict; filled when
    consistent with the paper's text; the default reading ringed; this
    replication's thresholds as dashed lines, the paper's number (where it
    gives one) as a grey band; above it, its counts.  Its points
    (the view named points...) are where a click chooses a reading."""
    base = (alt.Chart(data).transform_filter(chosen).transform_filter(f"datum.claim == {cid} && isValid(datum.y)")
            .transform_window(rank="row_number()", sort=[{"field": "y"}, {"field": "row"}])
            .transform_calculate(**{f"option_{d}": f"datum[{json.dumps(d)}] || {json.dumps(OPEN)}" for d in decisions})
            .transform_calculate(text_consistent="datum.consistent == 1 ? 'yes' : 'no'",
                                 text_default="datum.default == 1 ? 'yes' : 'no'"))
    x = alt.X("rank:Q", title="readings, ranked by the statistic", axis=alt.Axis(labels=False, ticks=False))
    y = alt.Y("y:Q", title=paper.CLAIMS[cid].statistic_label.replace("\n", " "), scale=alt.Scale(zero=False))
    colour = alt.Color("verdict:N", title="verdict", legend=alt.Legend(orient="top", direction="horizontal"),
                       scale=alt.Scale(domain=list(VERDICTS), range=[COLOURS[v] for v in VERDICTS]))
    tooltip = [alt.Tooltip("claim:Q", title="claim"), alt.Tooltip("reading:Q", title="reading"),
               *[alt.Tooltip(f"option_{d}:N", title=DECISION_WORDS.get(d, d)) for d in decisions],
               alt.Tooltip("statistic:N", title="statistic [95% interval]"),
               alt.Tooltip("verdict:N", title="verdict"),
               alt.Tooltip("text_consistent:N", title="consistent with the paper's text"),
               alt.Tooltip("text_default:N", title="the default reading")]
    intervals = base.mark_rule(opacity=0.35).encode(x=x, y="low:Q", y2="high:Q", color=colour)
    points = base.mark_point(size=28, filled=False, strokeWidth=1.2).properties(name="points").encode(
        x=x, y=y, color=colour, fill=alt.condition("datum.consistent == 1", colour.legend(None), alt.value("white")),
        tooltip=tooltip)
    default = base.transform_filter("datum.default == 1").mark_point(
        shape="diamond", size=180, filled=False, color="black", strokeWidth=1.5).encode(x=x, y=y)
    lines = alt.Chart(levels).transform_filter(f"datum.claim == {cid}")
    rules = lines.mark_rule(strokeDash=[5, 3], color="black").encode(y="level:Q")
    rule_words = lines.mark_text(align="right", dx=WIDTH / 2 - 4, dy=-6, fontSize=10).encode(
        y="level:Q", text="label:N")
    stated_ = alt.Chart(paper_numbers).transform_filter(f"datum.claim == {cid}")
    paper_band = stated_.mark_rect(opacity=0.15, color=PAPER_GREY, stroke=PAPER_GREY).encode(y="low:Q", y2="high:Q")
    paper_words = stated_.mark_text(align="left", x=4, dy=10, fontSize=10, color=PAPER_GREY).encode(
        y="high:Q", text="label:N")
    title = alt.TitleParams(textwrap.wrap(f"claim {cid}, the paper: \u201c{words}\u201d", 80), anchor="start",
                            fontSize=12, fontWeight="normal", offset=26)
    return alt.layer(paper_band, paper_words, intervals, points, default, rules, rule_words,
                     counts_view(data, chosen, cid)).properties(
        width=WIDTH, height=HEIGHT, title=title)


def shares_view(shares: alt.NamedData, cid: int) -> alt.Chart:
    """Each decision's share of claim `cid`'s statistic's variance (over every reading)."""
    chart = alt.Chart(shares, title="share of the statistic's variance").transform_filter(f"datum.claim == {cid}")
    return chart.mark_bar(color="#57606a").encode(
        y=alt.Y("decision:N", sort="-x", title=None), x=alt.X("share:Q", title="share (%)"),
        tooltip=[alt.Tooltip("decision:N"), alt.Tooltip("share:Q", title="share (%)", format=".1f")],
    ).properties(width=130, height=HEIGHT, name=f"shares_{cid}")


def learning_view(readings: alt.NamedData, curves: alt.NamedData, series: alt.NamedData, words: alt.NamedData,
                  levels: alt.NamedData) -> alt.VConcatChart:
    """The chosen reading (the clicked point): its words, and its claim's metrics
    against episodes, PQ and Q(λ), mean and 95% interval over seeds, beside the
    paper's numbers (grey bars) and this replication's rules (dashed), at the
    episodes each names."""
    picked = "isArray(pick.row) && datum.row == pick.row[0]"
    heading = (alt.Chart(readings).transform_filter(picked)
               .transform_lookup(lookup="claim", from_=alt.LookupData(words, "claim", ["words", "rule"]))
               .transform_calculate(line1="'chosen reading ' + datum.reading + ' (claim ' + datum.claim + '): '"
                                          " + datum.name",
                                    line2="'statistic ' + datum.statistic + ', ' + datum.verdict"
                                          " + ', judged at episode ' + format(datum.episode, ',')",
                                    line3="'the paper claims: ' + datum.words",
                                    line4="'this replication\u2019s rule: ' + datum.rule"))
    lines = [heading.mark_text(align="left", baseline="top", x=0, y=0, fontSize=12, fontWeight=w, lineBreak="\n")
             .encode(text=f"{f}:N").properties(width=2 * WIDTH, height=14 if f != "line4" else 28, name=f"chosen_{f}")
             for f, w in (("line1", "bold"), ("line2", "normal"), ("line3", "normal"), ("line4", "normal"))]
    x = alt.X("episode:Q", scale=alt.Scale(type="log"), title="episode")
    below = alt.Legend(orient="bottom", direction="horizontal")
    colour = alt.Color("algo:N", title="learner", legend=below, scale=alt.Scale(
        domain=[learner_label(a) for a in ALGOS], range=[to_hex(learner_colour(a, "black")) for a in ALGOS]))
    dash = alt.StrokeDash("metric:N", title="metric", legend=below)
    chosen = alt.Chart(curves).transform_filter(
        "isArray(pick.series) && indexof(pick.series[0], ' ' + datum.sid + ' ') >= 0").transform_lookup(
        lookup="sid", from_=alt.LookupData(series, "sid", ["algo", "metric"]))
    band = chosen.mark_area(opacity=0.18).encode(x=x, y="ci_low:Q", y2="ci_high:Q", color=colour, detail="sid:N")
    mean = chosen.mark_line(point=True).encode(
        x=x, y=alt.Y("mean:Q", title="mean over seeds, 95% interval (%)"), color=colour, strokeDash=dash,
        detail="sid:N", tooltip=[alt.Tooltip("algo:N", title="learner"), "metric:N",
                                 alt.Tooltip("episode:Q", format=","), alt.Tooltip("mean:Q", format=".2f"),
                                 alt.Tooltip("ci_low:Q", format=".2f"), alt.Tooltip("ci_high:Q", format=".2f")])
    marks = alt.Chart(levels).transform_filter("isArray(pick.claim) && datum.claim == pick.claim[0]")
    said, ruled = marks.transform_filter("datum.paper == 1"), marks.transform_filter("datum.paper == 0")
    paper_bars = said.mark_rule(strokeWidth=6, opacity=0.45, color=PAPER_GREY).encode(
        x="episode:Q", y="low:Q", y2="high:Q")
    paper_words = said.mark_text(align="right", dx=-6, fontSize=10, color=PAPER_GREY).encode(
        x="episode:Q", y="high:Q", text="label:N")
    rule_bars = ruled.mark_rule(strokeWidth=2, strokeDash=[5, 3], color="black").encode(
        x="episode:Q", y="low:Q", y2="high:Q")
    rule_words = ruled.mark_text(align="left", dx=6, fontSize=10).encode(x="episode:Q", y="low:Q", text="label:N")
    judged = alt.Chart(readings).transform_filter(picked).transform_calculate(
        label="'judged at episode ' + format(datum.episode, ',')")
    when = judged.mark_rule(color="#57606a").encode(x="episode:Q")
    when_words = judged.mark_text(align="left", dx=4, y=8, fontSize=10).encode(x="episode:Q", text="label:N")
    plot = alt.layer(band, mean, paper_bars, paper_words, rule_bars, rule_words, when, when_words).properties(
        width=2 * WIDTH, height=220, name="learning")
    title = "The learning curves of the chosen reading (click a point below to choose another)"
    return alt.vconcat(*lines, plot, spacing=4).properties(title=alt.TitleParams(title, anchor="start", fontSize=14))


INTRO = """<header style="font-family: sans-serif; max-width: 72em">
<h1 style="font-size: 1.4em">The reading search of this replication of PQ-learning</h1>
<p>Every claim of the paper judged under every reading of its open choices.  Choose one option per
decision, or any; each claim's counts and specification curve follow.  A claim's readings are the
distinct combinations of the decisions its statistic depends on: a decision it does not depend on
matches every option.  Point colour: the verdict; a filled point is a reading consistent with the
paper's text, a hollow one is not; the diamond rings the default reading (this replication's, the
first option of every decision).  Hover a point for its reading, click it for its learning
curves.</p>
<p>The paper's own numbers are grey, labelled &ldquo;the paper: &hellip;&rdquo; (and in its claims'
words); this replication's thresholds and rules, which the paper does not state, are black and
dashed, labelled &ldquo;this replication's &hellip;&rdquo;.</p>
</header>
<style>#controls .vega-bind { display: inline-block; margin: 0 1.5em 0.4em 0 }
#controls { font-family: sans-serif; margin: 0.5em 0 1em } #vis svg { flex-shrink: 0 }</style>
<div id="controls"></div>
"""


def explorer_html(table: pd.DataFrame, variants: pd.DataFrame, brief: pd.DataFrame, summary: pd.DataFrame,
                  options: dict, measures: dict, shares: pd.DataFrame) -> str:
    """results/explorer.html from readings.csv (`table`, its decisions read as
    text, empty cells kept), reading_variants.csv (`variants`, as text),
    readings_summary.csv (`brief`), summary.csv, the decisions' options
    (default first), the search's measures (readings.measures) and each
    decision's share of each claim's statistic's variance (claim, decision,
    share in percent)."""
    rows, series = readings_data(table, variants, options, measures)
    curves, names = curves_data(summary, series)
    tables = {"readings": (rows, ["row", "reading", "claim", "y", "low", "high", "episode", "consistent",
                                  "default"]),
              "curves": (curves, ["sid", "episode", "mean", "ci_low", "ci_high"]),
              "series": (names, ["sid"]),
              "words": (pd.DataFrame({"claim": brief.claim, "words": brief["the paper claims"], "rule": [
                  "\n".join(textwrap.wrap(paper.CLAIMS[c].rule, 120)) for c in brief.claim]}), ["claim"]),
              "shares": (shares.assign(decision=[DECISION_WORDS.get(d, d) for d in shares.decision]),
                         ["claim", "share"]),
              "levels": (statistic_levels(), ["claim", "level"]),
              "paper_levels": (paper_levels(), ["claim", "low", "high"]),
              "curve_marks": (curve_marks(paper.checkpoints(summary)), ["claim", "paper", "episode", "low", "high"])}
    named = {name: named_csv(name, *t) for name, t in tables.items()}
    ref = {name: r for name, (r, _) in named.items()}
    params, chosen = choices(options)
    defaults = rows[rows.default == 1]
    start = defaults.loc[defaults.y.notna()].iloc[0] if defaults.y.notna().any() else defaults.iloc[0]
    cells = []
    for cid, said, _ in tables["words"][0].itertuples(index=False):
        cells += [curve_view(ref["readings"], ref["levels"], ref["paper_levels"], chosen, cid, said, list(options)),
                  shares_view(ref["shares"], cid)]
    grid = alt.concat(*cells, columns=2, spacing=30)  # a claim a row, its curve and its shares: 1,280 px hold it
    # the chosen reading: one selection over every claim's points (named by
    # their place in the grid), the default reading's at first
    pick = alt.TopLevelSelectionParameter(
        name="pick", select=alt.PointSelectionConfig(type="point", fields=["row", "claim", "episode", "series"],
                                                     on="click", clear=False),
        value=[{"row": int(start.row), "claim": int(start.claim), "series": start.series,
                "episode": None if math.isnan(start.episode) else int(start.episode)}],
        views=[layer.name for cell in grid.concat if isinstance(cell, alt.LayerChart) for layer in cell.layer
               if str(layer.name).startswith("points")])
    page = alt.vconcat(learning_view(ref["readings"], ref["curves"], ref["series"], ref["words"], ref["curve_marks"]),
                       grid, spacing=30).resolve_scale(color="independent")
    page = page.properties(params=[pick, *(p.param for p in params)],
                           datasets={name: text for name, (_, text) in named.items()})
    html = page.to_html(inline=True, embed_options={"renderer": "svg", "actions": False})
    html = html.replace("<head>", "<head>\n  <title>pqrep: the reading search</title>", 1)
    return html.replace('<body>\n', "<body>\n" + INTRO, 1)
