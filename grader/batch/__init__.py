"""Grading a whole class: ``salamander-grader batch SUBMISSIONS --out DIR``.

One way through, one module per concept:

* :mod:`~grader.batch.discovery`: which files are the submissions (a folder of ``.py``
  files, a folder of per-student folders, a zip of either, or an LMS's export read by
  :mod:`grader.lms`) and the one controller of each; copying a submission into a
  private folder before it is run;
* :mod:`~grader.batch.selection`: the slice (``--shard K/N``) or the students
  (``--student``) a batch grades, and the ``--dry-run`` plan;
* :mod:`~grader.batch.cache`: what a grade depends on (a sha256 of the submission's
  files, the scenarios, the limits and the grader's code) and the stored record of each
  submission, which lets a rerun skip what is already graded and resume a stopped batch;
* :mod:`~grader.batch.worker`: grading one submission in its own worker process
  (``grade(..., jobs=1)``: one core per job) and writing its reports to a fresh folder;
* :mod:`~grader.batch.runner`: the pool of worker processes, deadlines, crashes, a line
  per finished submission, Ctrl-C, and the rule that a failed grading run never
  replaces an existing grade;
* :mod:`~grader.batch.gradebook`: ``grades.csv`` and ``grades.json`` from the records;
* :mod:`~grader.batch.summary`: ``summary.html`` for the TA (histogram, pass rates,
  the most common diagnostics);
* :mod:`~grader.batch.manifest` and :mod:`~grader.batch.merge`: what an output folder
  holds, and ``salamander-grader merge`` joining the shards' folders into one.

The student's code never writes into the output folder: its child process is confined
(``grader.sandbox``) and every file of the output folder is written by the grader, from
its own records, after the child is gone.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from grader.batch.runner import BatchOptions, BatchResult, run_batch

__all__ = ["BatchOptions", "BatchResult", "run_batch"]


def __getattr__(name: str) -> Any:
    """The runner's names, imported when first asked for: a command that needs only
    :mod:`~grader.batch.discovery` (``check``, ``run``) then starts without the runner's
    report writers and their plotting library."""
    if name in __all__:
        from grader.batch import runner

        return getattr(runner, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
