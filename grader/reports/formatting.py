"""How numbers and values from tasks are shown to people (console, Markdown, HTML).

One place so that "1.4" in the console is "1.4" in the report: 4 significant digits,
no scientific notation for ordinary magnitudes, long sequences shortened.
"""

from __future__ import annotations

import math
from typing import Any

from grader.reports.plain import to_plain

MAX_ITEMS = 12


def format_number(x: float) -> str:
    """``x`` with 4 significant digits ("1.4", "0.5236", "-12.35", "3e-06")."""
    if not math.isfinite(x):
        return "n/a" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    if x == 0:
        return "0"
    if float(x).is_integer() and abs(x) < 1e9:
        return str(int(x))
    return f"{x:.4g}"


def format_score(score: float, max_score: float) -> str:
    """``"12.5/25"``: points without trailing zeros."""
    return f"{format_number(round(float(score), 2))}/{format_number(float(max_score))}"


def format_value(value: Any) -> str:
    """Any metric or measured/expected value as one line of text."""
    value = to_plain(value)
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int | float):
        return format_number(float(value))
    if isinstance(value, list):
        items = [format_value(v) for v in value[:MAX_ITEMS]]
        more = f", … ({len(value)} items)" if len(value) > MAX_ITEMS else ""
        return "[" + ", ".join(items) + more + "]"
    if isinstance(value, dict):
        parts = [f"{k}={format_value(v)}" for k, v in list(value.items())[:MAX_ITEMS]]
        more = ", …" if len(value) > MAX_ITEMS else ""
        return "{" + ", ".join(parts) + more + "}"
    return str(value)


def format_measurements(values: dict[str, Any]) -> str:
    """``"frequency_hz=2.8, amplitude=0.5"`` for a diagnostic's measured/expected dict."""
    return ", ".join(f"{k}={format_value(v)}" for k, v in values.items())


def first_diagnostic(diagnostics: list[Any]) -> Any | None:
    """The finding to show in one line: the first that costs points (an error; the tasks
    list them root cause first), else None. A note (a warning or info: an advisory, an
    accepted alternative) is never the first finding, so a task that passed shows none."""
    for d in diagnostics:
        if d.severity == "error":
            return d
    return None
