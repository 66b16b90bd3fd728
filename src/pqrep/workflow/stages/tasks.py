"""The standard tasks' stage: every task beside the robot in one table, and
its rows of the claims table (the figures: stages.figures.tasks)."""
from types import SimpleNamespace

from pqrep import artefacts
from pqrep.judge import tasks as task_judge
from pqrep.layout import TRUTH_KEYS
from pqrep.workflow.stages.tables import load_summary


def tasks(summary_path: str, truth_paths: list[str], spec: list, out: SimpleNamespace) -> None:
    """Every task of the config beside the robot's: `out.table` (tasks.csv),
    `out.claims` and `out.md`.  `spec`: one (variant, label, beta) per ground
    truth of `truth_paths`."""
    summary = load_summary(summary_path)
    info = {}
    for s, path in zip(spec, truth_paths, strict=True):
        truth = artefacts.load_npz(path, TRUTH_KEYS)
        diag = task_judge.diagnostics(truth, truth["coords"], s["beta"])
        info[s["variant"]] = (s["label"], *truth["Q"].shape, diag)
    frame = task_judge.table(summary, info)
    verdicts = task_judge.claims(frame)
    artefacts.save_csv(out.table, frame)
    artefacts.save_csv(out.claims, verdicts)
    artefacts.save_text(out.md, task_judge.markdown(frame, verdicts))
