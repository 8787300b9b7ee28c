"""Forking the grader's own helper processes so that the terminal's Ctrl-C stays the
grader's.

Ctrl-C at a terminal signals every process of its foreground group. A child the grader
forks (a confined compile or tool run, the namespace probe) is in that group until it
calls ``setsid``, and it runs Python code before it does: CPython's at-fork handlers,
then the child's own. Interrupted there, it printed a traceback ("Exception ignored in
_after_fork") under the grader's one line, or, interrupted before its ``try`` began,
carried on as a copy of the grader with the grader's output still open, and the check
never ended. The terminal's signals are blocked in the forking thread for the fork;
the child drops whatever of them arrived, once it has its own session, and unblocks
them. The grader itself still gets them: another thread (the main one) takes them.
"""

from __future__ import annotations

import os
import signal

#: what a terminal sends its foreground group (Ctrl-C, Ctrl-\)
TERMINAL_SIGNALS = frozenset({signal.SIGINT, signal.SIGQUIT})


def fork_held() -> int:
    """``os.fork()`` with the terminal's signals blocked in the child (0 is returned
    there) until :func:`release_in_child`; the parent's mask is as it was."""
    before = signal.pthread_sigmask(signal.SIG_BLOCK, TERMINAL_SIGNALS)
    try:
        pid = os.fork()
    except BaseException:
        signal.pthread_sigmask(signal.SIG_SETMASK, before)
        raise
    if pid:
        signal.pthread_sigmask(signal.SIG_SETMASK, before)
    return pid


def release_in_child() -> None:
    """In a child of :func:`fork_held`, once it is out of the terminal's group (after
    ``setsid``): the terminal's signals that arrived meanwhile dropped, then unblocked,
    at their default action (the grader's handlers are not the child's)."""
    for number in TERMINAL_SIGNALS:
        signal.signal(number, signal.SIG_IGN)  # a pending one is discarded
    signal.pthread_sigmask(signal.SIG_UNBLOCK, TERMINAL_SIGNALS)
    for number in TERMINAL_SIGNALS:
        signal.signal(number, signal.SIG_DFL)
