"""The exit status of ``check``, ``run``, ``batch`` and ``merge``: one meaning each.

A script or CI job can tell apart "the student's file is not good enough" (1), "you
called it wrong" (2) and "the grader failed" (3) without reading the output.
"""

from __future__ import annotations

import os
import re
import sys

#: the work was done: graded (whatever the score), run, gradebook written
OK = 0
#: ``check`` only: the controller could not be graded, or is below ``--fail-under``
NOT_GRADED = 1
#: a usage error (a missing or unreadable file or folder, an unknown task or scenario, a
#: bad option, an output that cannot be written), said in one line before any grading
USAGE = 2
#: the grader itself failed (a bug of ours, never the student's doing)
INTERNAL = 3
#: stopped by Ctrl-C (SIGINT, 128 + 2) or SIGTERM; ``batch`` has written what it graded
INTERRUPTED = 130

EPILOG = f"""\
exit status (check, run, batch, merge):
  {OK}    done: graded (whatever the score), run, or gradebook written
  {NOT_GRADED}    check: the controller could not be graded, or is below --fail-under
  {USAGE}    usage error: bad option, missing input, an output that cannot be written
  {INTERNAL}    the grader itself failed (a bug of ours, not the student's)
  {INTERRUPTED}  stopped by Ctrl-C or SIGTERM (batch: what was graded is in the
       gradebook; rerun the same command to go on)"""

_ROLE = re.compile(r":[a-z]+:`~?([^`]+)`")
_LITERAL = re.compile(r"``([^`]+)``|`([^`]+)`")


def plain(doc: str | None) -> str:
    """A docstring as ``--help`` shows it: reStructuredText's literal and role markup
    gone (``--json`` and `--json` -> --json, :mod:`grader.lms` -> grader.lms)."""
    text = _ROLE.sub(lambda m: m[1].rsplit(".", 1)[-1] if m[0].startswith(":mod:`~")
                     else m[1], doc or "")
    return _LITERAL.sub(lambda m: m[1] or m[2], text).strip() + "\n"


def internal_error(prog: str, exc: BaseException) -> int:
    """Say that the grader failed (one line, or the traceback with
    SALAMANDER_GRADER_DEBUG=1) and return :data:`INTERNAL`."""
    if os.environ.get("SALAMANDER_GRADER_DEBUG"):
        raise exc
    print(f"{prog}: internal error: {type(exc).__name__}: {exc} "
          f"(set SALAMANDER_GRADER_DEBUG=1 for details)", file=sys.stderr)
    return INTERNAL
