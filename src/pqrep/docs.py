"""`pqrep docs`: the repository's copies of what `make all` measured, so that
no number in the README or docs/ can drift from the results.

    pqrep docs [RESULTS] [--docs DOCS] [--readme README.md]

copies the figures the docs show into docs/figures/, the claims table, the
reading search's summary and the standard tasks' table into docs/results/
(Markdown and CSV), and writes the README's verdict table between its two
markers from them.  It reads results/ and writes nothing there.
"""
import shutil
from pathlib import Path

import pandas as pd

from pqrep import artefacts

# results/figures/<name> -> docs/figures/<flat name>
FIGURES = {f"{f}.png": f"{f}.png" for f in
           ["fig4", "fig5", "fig6a", "fig6b", "fig7", "fig8", "fig9", "fig10", "ablation_beta",
            "ablation_switches", "ablation_baselines", "compute_baselines", "sweep_noise",
            "ablation_continuous", "scale_scale", "tasks", "tasks_why", "readings"]}
FIGURES |= {"best/fig5.png": "best_fig5.png", "best/fig9.png": "best_fig9.png"}
TABLES = ["claims.csv", "claims.md", "readings_summary.csv", "readings_summary.md", "tasks.md",
          "tasks_claims.csv", "reading_variants.csv"]
START, END = "<!-- verdicts: written by `make docs` -->", "<!-- end of verdicts -->"


def verdict_table(claims: pd.DataFrame, readings: pd.DataFrame | None) -> str:
    """The README's verdict table: every claim, its verdict under the paper's
    stated setting with the figure it turns on, and for the paper's claims
    how many readings it holds under, the decision that matters most and,
    for a claim that holds under none, why."""
    by_claim = readings.set_index("claim") if readings is not None else None
    lines = ["| # | the claim | verdict (the paper's setting) | measured | holds under | what decides it |",
             "| --- | --- | --- | --- | --- | --- |"]
    for r in claims.itertuples():
        held, decides = "", ""
        if by_claim is not None and r.id in by_claim.index:
            s = by_claim.loc[r.id]
            held = f"{s['holds']} of {s['readings']} readings ({s['partly']} partly)"
            decides = s["decision that matters most"]
            why = s.get("why it holds under none")
            if isinstance(why, str) and why:
                decides += f"; none holds: {why}"
        lines.append(f"| {r.id} | {r.claim} | **{r.verdict}** | {r.measured} | {held} | {decides} |")
    return "\n".join(lines) + "\n"


def write_readme(readme: Path, table: str) -> None:
    text = readme.read_text()
    if START not in text or END not in text:
        raise artefacts.ArtefactError(f"{readme}: has no verdict markers ({START} ... {END})")
    head, rest = text.split(START, 1)
    _, tail = rest.split(END, 1)
    artefacts.save_text(readme, f"{head}{START}\n{table}{END}{tail}")


def make_docs(results: Path, docs: Path, readme: Path) -> list[str]:
    """Copy and write; returns the files written."""
    results, docs = Path(results), Path(docs)
    copies = [(results / "figures" / name, docs / "figures" / flat) for name, flat in FIGURES.items()]
    copies += [(results / "tables" / name, docs / "results" / name) for name in TABLES]
    for source, target in copies:
        if not source.is_file():
            raise artefacts.ArtefactError(f"{source}: missing (run `make all` first)")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, target)
    written = [str(target) for _, target in copies]
    claims = artefacts.load_csv(results / "tables" / "claims.csv")
    readings = artefacts.load_csv(results / "tables" / "readings_summary.csv")
    table = verdict_table(claims, readings)
    artefacts.save_text(docs / "results" / "verdicts.md", table)
    write_readme(Path(readme), table)
    return written + [str(docs / "results" / "verdicts.md"), str(readme)]
