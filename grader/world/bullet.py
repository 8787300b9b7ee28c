"""The one place PyBullet is imported.

PyBullet's extension prints its build time on the C-level standard error when it is
imported; that line would land in every ``run`` summary and every student's log.
The import is done here once with file descriptors 1 and 2 pointed at /dev/null
(Python-level errors of the import still raise as usual).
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
        sys.stderr.flush()
        saved = (os.dup(1), os.dup(2))
    except (OSError, ValueError):  # no usable standard streams: nothing to protect
        import pybullet

        return pybullet
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        import pybullet

        _flush_c_stdio()  # C buffers the line when the stream is not a terminal
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)
    return pybullet


pb = _import_quietly()
