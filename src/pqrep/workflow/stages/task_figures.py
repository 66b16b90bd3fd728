"""The standard tasks' figures, from the tasks table (stages.tasks)."""
from types import SimpleNamespace

from pqrep import artefacts
from pqrep.judge import tasks as task_judge
from pqrep.plots import tasks as task_plots
from pqrep.plots.style import save
from pqrep.workflow.stages.tables import load_summary


def tasks(summary_path: str, table_path: str, claims_path: str, out: SimpleNamespace) -> None:
    """The standard tasks' figures from their table: `out.png`/`out.pdf`
    (return gap against episodes) and `out.why_png`/`out.why_pdf` (PQ
    against the best baseline, and what stands against it)."""
    summary = load_summary(summary_path)
    frame = artefacts.load_csv(table_path, task_judge.COLUMNS)
    verdicts = artefacts.load_csv(claims_path, task_judge.CLAIM_COLUMNS)
    save(task_plots.tasks_figure(summary, frame), out.png, out.pdf)
    save(task_plots.tasks_why_figure(frame, verdicts), out.why_png, out.why_pdf)
