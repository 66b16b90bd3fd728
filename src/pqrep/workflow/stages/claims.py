"""The claims stage: the claims table beside the paper's words."""
from collections.abc import Sequence
from types import SimpleNamespace

from pqrep import artefacts
from pqrep.judge import claims as paper_claims
from pqrep.judge import tasks as task_judge
from pqrep.workflow.stages.tables import load_summary


def claims(summary_path: str, states: dict[str, int], declared: dict, out: SimpleNamespace,
           tasks_paths: Sequence[str] = (), readings_paths: Sequence[str] = ()) -> None:
    """The claims table as `out.csv`, `out.md`, `out.html` (a page of its own)
    and `out.landing` (the short table the report opens on), judged from the
    summary rows the claims read, written as `out.inputs`.  `states`:
    variant -> its number of states; `declared`: the claims beyond the paper
    that the config's studies judge (plan.claims); `tasks_paths`: [tasks_claims.csv] when
    the config runs standard tasks; `readings_paths`: [readings_summary.csv]
    when it runs a reading search."""
    tasks = artefacts.load_csv(tasks_paths[0], task_judge.CLAIM_COLUMNS) if tasks_paths else None
    readings = artefacts.load_csv(readings_paths[0]) if readings_paths else None
    declared = {int(k): v for k, v in declared.items()}
    read = paper_claims.inputs(load_summary(summary_path), declared)
    table = paper_claims.table(read, states, declared, tasks, readings)
    artefacts.save_csv(out.inputs, read)  # what the table was judged from (docs/results publishes it)
    artefacts.save_csv(out.csv, table)
    artefacts.save_text(out.md, paper_claims.markdown(table))
    artefacts.save_text(out.html, paper_claims.html_page(table, "The paper's claims beside what this replication measured"))
    landing = ("id", "claim", "verdict", "measured") + (("readings",) if readings is not None else ())
    artefacts.save_text(out.landing, paper_claims.html(table, landing))


def more_seeds(summary_path: str, claims_path: str, variant: str, states: dict[str, int],
               out: SimpleNamespace) -> None:
    """The claims that read the paper variant alone (judge.claims.PAPER_IDS),
    judged again on the rows of `variant` (the paper's settings, more
    seeds), beside the verdicts over the paper's seeds: `out.csv`, `out.md`."""
    summary = load_summary(summary_path)
    claims = artefacts.load_csv(claims_path, paper_claims.COLUMNS)
    table = paper_claims.more_seeds(summary, claims, variant, states)
    artefacts.save_csv(out.csv, table)
    artefacts.save_text(out.md, paper_claims.seeds_markdown(table))
