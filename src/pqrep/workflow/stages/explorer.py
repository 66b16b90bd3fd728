"""The reading search's page (results/explorer.html): its four tables read,
the page written by pqrep.plots.explorer."""
from pqrep import artefacts
from pqrep.judge import readings as readings_judge
from pqrep.plots import explorer
from pqrep.workflow.stages.tables import load_summary


def explorer_page(paths: dict, plan: dict, page: str) -> None:
    """results/explorer.html from readings.csv, reading_variants.csv,
    readings_summary.csv and summary.csv (`paths`: table, variants, summary,
    curves); `plan`: options (decision -> its options, the default first)
    and measures (readings.measures)."""
    options = plan["options"]
    table = artefacts.load_csv(paths["table"], [*options, "reading", "claim", "statistic", "verdict", "consistent",
                                                "default"], text=options)
    variants = artefacts.load_csv(paths["variants"], ["variant", "algo"], text=["variant", "algo", *options])
    brief = artefacts.load_csv(paths["summary"], ["claim", "the paper claims"])
    summary = load_summary(paths["curves"])
    shares = readings_judge.shares(table, list(options))
    shares = (shares.groupby(["claim", "decision"], sort=False).variance_share.first().mul(100)
              .rename("share").reset_index())
    html = explorer.explorer_html(table, variants, brief, summary, options, plan["measures"], shares)
    artefacts.save_text(page, html)
