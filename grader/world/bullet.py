"""The one place PyBullet is imported.

PyBullet's extension prints its build time on the C-level standard output when it is
imported; that line would land in every ``run`` summary and, worse, in anything a
tool reads from our stdout. The import is done here once with file descriptor 1
pointed at /dev/null.
"""

from __future__ import annotations

import os
import sys
from types import ModuleType


def _flush_c_stdio() -> None:
    try:
        import ctypes

        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


def _import_quietly() -> ModuleType:
    try:
        sys.stdout.flush()
        saved = os.dup(1)
    except (OSError, ValueError):  # no usable stdout: nothing to protect
        import pybullet

        return pybullet
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        import pybullet

        # the line sits in C's stdout buffer when stdout is not a terminal: flush it
        # into /dev/null now, or it would come out when the process exits
        _flush_c_stdio()
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)
    return pybullet


pb = _import_quietly()
