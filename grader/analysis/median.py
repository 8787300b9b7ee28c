"""The median of a set of numbers, exactly as ``np.median`` gives it.

``np.median`` imports ``numpy.ma`` on its first call (to check a masked array for NaN),
a tenth of a check's grading in a command that does nothing else with it; this takes
the two middle values of a partition, as ``np.median`` does, and their mean the same
way ((a + b) / 2), so the result is the same float.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def median(values: Any) -> float:
    """The median of ``values`` (flattened), NaN if one is NaN or there are none."""
    a = np.asarray(values, dtype=float).ravel()
    n = a.size
    if n == 0 or bool(np.isnan(a).any()):
        return math.nan
    low, high = (n - 1) // 2, n // 2
    part = np.partition(a, (low, high))
    return float((part[low] + part[high]) / 2)
