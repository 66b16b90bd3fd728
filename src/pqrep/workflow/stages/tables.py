"""The tables over runs: every run's metrics in long form and the summary
over seeds."""
import io
from pathlib import Path

import numpy as np
import pandas as pd

from pqrep import artefacts
from pqrep.measure import aggregate
from pqrep.measure.metrics import COUNTERS, RUN_COLUMNS


def load_run_table(path: str, episodes: list[int]) -> pd.DataFrame:
    """A run's metrics table; refuses one that is truncated or not of this config."""
    table = artefacts.load_csv(path, RUN_COLUMNS)
    if not (_complete_rows(table).all() and table.episode.tolist() == list(episodes)):
        raise artefacts.ArtefactError(f"{path}: truncated or corrupt (expected one complete row for each "
                               f"of the episodes {list(episodes)})")
    return table


def _complete_rows(table):
    # value errors are NaN on a task with no Q* > 0 (CliffWalking): not a sign of truncation
    return table[["episode", *COUNTERS, "pct_learned"]].notna().to_numpy().all(axis=1)


def joined_run_tables(paths: list[str], episodes: list[int]) -> tuple[pd.DataFrame, list[int]] | None:
    """Every run's metrics table, one after another, and each one's rows: one
    read_csv over the files' rows joined, when they share the header (a
    sweep's 808 small tables took 4 s read one by one; the same parser reads
    the same cells, so the values are those of load_run_table).  None when a
    file is missing, has another header, does not parse, or is incomplete:
    then each is read alone, which names the first bad one."""
    try:
        texts = [Path(path).read_text() for path in paths]
    except (OSError, UnicodeDecodeError):
        return None
    header = ",".join(RUN_COLUMNS) + "\n"
    if not texts or not all(t.startswith(header) for t in texts):
        return None
    bodies = [t[len(header):] for t in texts]
    bodies = [b if b.endswith("\n") or not b else b + "\n" for b in bodies]
    sizes = [b.count("\n") for b in bodies]
    try:
        frame = pd.read_csv(io.StringIO(header + "".join(bodies)))
    except Exception:  # noqa: BLE001 (read alone, the bad file is named)
        return None
    if len(frame) != sum(sizes):  # blank lines, which read_csv skips
        return None
    complete, episode = _complete_rows(frame), frame.episode.to_numpy()
    bounds = np.cumsum([0, *sizes])
    for a, b, e in zip(bounds[:-1], bounds[1:], episodes):
        if not (complete[a:b].all() and episode[a:b].tolist() == list(e)):
            return None
    return frame, sizes


def aggregate_tables(runs: list[tuple], paths: list[str], out_metrics: str, out_summary: str, spec: dict) -> None:
    """`runs`: (variant, regime, algo, seed) of every run, `paths` their csv;
    `spec`: bootstrap (its settings) and episodes (variant -> the checkpoints
    every run of it must have)."""
    episodes, bootstrap = spec["episodes"], spec["bootstrap"]
    runs = [tuple(run) for run in runs]
    joined = joined_run_tables(paths, [episodes[v] for v, *_ in runs])
    if joined is not None:
        long = aggregate.wide_to_long(joined[0], runs, joined[1])
    else:
        long = aggregate.long_table([(*run, load_run_table(path, episodes[run[0]]))
                                     for run, path in zip(runs, paths)])
    artefacts.save_csv(out_metrics, long)
    artefacts.save_csv(out_summary, aggregate.summary(long, bootstrap["confidence"], bootstrap["resamples"],
                                               bootstrap["method"], bootstrap["seed"]))


def joined_tables(metrics_paths: list[str], summary_paths: list[str], out_metrics: str, out_summary: str) -> None:
    """metrics.csv and summary.csv of every variant: the variants' own tables
    (rule variant_tables, in the order of their names) one after another.
    Each is sorted by variant first, so the result is the table computed over
    every run at once, byte for byte."""
    artefacts.save_text(out_metrics, joined_text(metrics_paths, aggregate.LONG_COLUMNS))
    artefacts.save_text(out_summary, joined_text(summary_paths, aggregate.SUMMARY_COLUMNS))


def joined_text(paths: list, columns: tuple[str, ...]) -> str:
    """The CSV tables `paths`, each of the columns `columns`, as one."""
    header = ",".join(columns) + "\n"
    bodies = []
    for path in paths:
        text = _read_text(path)
        if not (text.startswith(header) and text.endswith("\n")):
            raise artefacts.ArtefactError(f"{path}: truncated or corrupt (not a table of columns {', '.join(columns)})")
        bodies.append(text[len(header):])
    return header + "".join(bodies)


def _read_text(path):
    # not in pqrep.artefacts: every run's code version reads that module, and an
    # edit there would recompute every run
    try:
        return Path(path).read_text()
    except FileNotFoundError:
        raise artefacts.ArtefactError(f"{path}: missing") from None
    except (OSError, UnicodeDecodeError) as e:
        raise artefacts.ArtefactError(f"{path}: unreadable ({type(e).__name__}: {e})") from None


def load_summary(paths: str | Path | list[str]) -> pd.DataFrame:
    """The summary rows of one table, or of several one after another (the
    variants' own tables, rule variant_tables)."""
    return _load(paths, aggregate.SUMMARY_COLUMNS)


def load_tables(summary_paths: str | list[str], metrics_paths: str | list[str]) -> tuple[pd.DataFrame, pd.DataFrame]:
    return load_summary(summary_paths), _load(metrics_paths, aggregate.LONG_COLUMNS)


def _load(paths, columns):
    if isinstance(paths, (str, Path)):
        return artefacts.load_csv(paths, columns)
    return pd.concat([artefacts.load_csv(p, columns) for p in paths], ignore_index=True)
