"""`ltldmp run` from Python (experiments/runner): ltldmp.run, see help(ltldmp.run)."""

import csv
import os
import pathlib
import warnings

from ._ltldmp import _run_experiment

__all__ = ["run"]


def _number(text):
    """int or float for a CSV cell that is one, else the text."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_results(path):
    """The rows of a results.csv as a list of dicts, numbers as int or float (empty cells and
    text stay strings)."""
    with open(path, newline="") as f:
        return [{key: _number(value) for key, value in row.items()} for row in csv.DictReader(f)]


def run(experiment, out=None, jobs=1, shard=None, retry_failed=False):
    """Runs an experiment file as `ltldmp run FILE --out OUT --jobs JOBS [--shard K/N]` does,
    with the same runner and experiment kinds, and returns the rows of OUT/results.csv as a list
    of dicts (columns: run, every setting, the metrics, seconds, status, failure; numbers as
    int / float).

    experiment    the YAML file, a relative path from the current folder as the CLI reads it
                  (e.g. experiments/paper/quick_one_shot.yaml from a checkout's top folder)
    out           the results folder; None: results/<name of the experiment>, as the CLI
    jobs          runs in parallel (threads), >= 1
    shard         "K/N" to run only every N-th run starting at K (the CLI's --shard), or None
    retry_failed  rerun runs recorded as failed

    Runs already in the folder are kept (resumable, as the CLI). Progress goes to sys.stderr,
    one line per run (as `ltldmp run` prints it when stderr is not a terminal). A bad file or
    argument raises ValueError with the CLI's message; failed runs give a RuntimeWarning and
    their rows (status "failed", failure says why).

    Ctrl-C (KeyboardInterrupt) stops the experiment cleanly: no further run starts, the runs
    in progress finish and are recorded (a run cannot be cut short midway), results.csv and
    table.md are merged from the finished runs, and then KeyboardInterrupt is raised. As after
    the command line is interrupted, the finished runs are kept and running again does the
    rest.
    """
    path = pathlib.Path(os.fspath(experiment))
    if isinstance(jobs, bool) or not isinstance(jobs, int):
        raise ValueError(f"jobs: expected an integer >= 1, got {jobs!r}")
    code, folder, _table = _run_experiment(str(path), "" if out is None else os.fspath(out),
                                           jobs, "" if shard is None else str(shard),
                                           bool(retry_failed))
    rows = read_results(pathlib.Path(folder) / "results.csv")
    if code != 0:
        failed = sum(1 for row in rows if row.get("status") != "ok")
        warnings.warn(f"{failed} of {len(rows)} runs failed; see the failure column of "
                      f"{folder}/results.csv", RuntimeWarning, stacklevel=2)
    return rows
