"""Conversion of report data to JSON-native values (numpy scalars/arrays, paths, tuples).

Tasks put numpy numbers in ``metrics`` and diagnostics; every writer that emits JSON
or text goes through :func:`to_plain` so that the output never depends on numpy types.
Non-finite floats become ``None`` (JSON has no NaN/inf, and Gradescope rejects them).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, is_dataclass
from pathlib import PurePath
from typing import Any

import numpy as np


def to_plain(value: Any) -> Any:
    """Return ``value`` as dicts (string keys), lists, str, int, float, bool and None."""
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        f = float(value)
        return f if math.isfinite(f) else None
    if isinstance(value, np.ndarray):
        return [to_plain(v) for v in value.tolist()]
    if isinstance(value, Mapping):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple | set | frozenset):
        items = sorted(value, key=str) if isinstance(value, set | frozenset) else value
        return [to_plain(v) for v in items]
    if isinstance(value, PurePath):
        return str(value)
    if is_dataclass(value) and not isinstance(value, type):
        return to_plain(asdict(value))
    if hasattr(value, "item"):  # other numpy-like scalars
        return to_plain(value.item())
    return str(value)
