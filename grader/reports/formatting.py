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
    if isinstance(value, dict):  # a record: its keys in words, no braces
        parts = [f"{humanize(k)} {format_value(v)}" for k, v in list(value.items())[:MAX_ITEMS]]
        more = ", …" if len(value) > MAX_ITEMS else ""
        return "(" + ", ".join(parts) + more + ")"
    return str(value)


#: unit suffixes of our keys, longest first: "forward_speed_bl_s" -> "forward speed (BL/s)"
_UNITS: tuple[tuple[str, str], ...] = (
    ("_bl_s", "BL/s"), ("_deg_s", "°/s"), ("_rad_s", "rad/s"), ("_m_s", "m/s"),
    ("_hz", "Hz"), ("_rad", "rad"), ("_deg", "°"), ("_pct", "%"), ("_ms", "ms"),
    ("_mb", "MB"), ("_s", "s"), ("_m", "m"),
)
#: words the keys abbreviate
_WORDS = {"bl": "body lengths", "ref": "reference", "rms": "RMS", "com": "centre of mass",
          "ds": "distance sensor", "eyel": "left eye", "eyer": "right eye", "gps": "GPS"}


def humanize(key: object) -> str:
    """A key of ours (``snake_case``, unit last) in words for people:
    ``"forward_speed_bl_s"`` -> ``"forward speed (BL/s)"``, ``"legs_wrong_angle"`` ->
    ``"legs wrong angle"``. Text that is not snake_case comes back unchanged."""
    text = str(key)
    if not text or " " in text or "_" not in text.strip("_"):
        return text
    unit = ""
    lowered = text.lower()
    for suffix, name in _UNITS:
        if lowered.endswith(suffix) and len(text) > len(suffix):
            text, unit = text[: -len(suffix)], name
            break
    words = [_WORDS.get(w.lower(), w) for w in text.split("_") if w]
    return " ".join(words) + (f" ({unit})" if unit else "")


def measured_and_expected(measured: dict[str, Any], expected: dict[str, Any]
                          ) -> list[tuple[str, str, str]]:
    """(quantity in words, measured, expected) rows of a finding, side by side: the
    measured keys first, then the expected ones that were not measured ("" where a side
    has no value)."""
    keys = list(measured) + [k for k in expected if k not in measured]
    return [(humanize(k), _shown(measured[k]) if k in measured else "",
             _shown(expected[k]) if k in expected else "") for k in keys]


def _shown(value: Any) -> str:
    """A measured or expected value; a name of ours (a part, a feature) in words."""
    value = to_plain(value)
    if isinstance(value, str):
        return humanize(value)
    if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        return "; ".join(format_value(v)[1:-1] for v in value[:MAX_ITEMS])
    if isinstance(value, list) and value and all(isinstance(v, str) for v in value):
        return ", ".join(humanize(v) for v in value[:MAX_ITEMS])
    return format_value(value)


#: metrics a writer shows as the task's parts, not as numbers
PART_KEYS = ("components", "not_judged")


def describe_record(record: dict[str, Any]) -> str:
    """One line for a record of numbers (a bench segment, a mode switch), keys in words."""
    return format_value(record)[1:-1]


def readable_metrics(metrics: dict[str, Any]) -> list[tuple[str, list[str]]]:
    """A task's numbers as people read them: (quantity in words, its lines). A value is
    one line; a record or a list of records is a line per record, keys in words. The
    parts (:data:`PART_KEYS`) are left to the parts table."""
    out: list[tuple[str, list[str]]] = []
    for key, value in metrics.items():
        if key in PART_KEYS:
            continue
        value = to_plain(value)
        if isinstance(value, dict):
            lines = [describe_record(value)]
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            lines = [describe_record(v) for v in value[:MAX_ITEMS]]
            if len(value) > MAX_ITEMS:
                lines.append(f"… ({len(value)} in all)")
        else:
            lines = [format_value(value)]
        out.append((humanize(key), lines))
    return out


def parts_rows(task_score: float, task_max: float, metrics: dict[str, Any]
               ) -> list[tuple[str, str, str, str]]:
    """(part in words, earned, of, verdict) for each part of a task, then the share given
    only when every part is right; empty when the task reports no parts."""
    parts = metrics.get("components")
    if not isinstance(parts, dict) or not parts:
        return []
    not_judged = metrics.get("not_judged", {})
    rows = []
    earned_parts = points_parts = 0.0
    for name, part in parts.items():
        if not isinstance(part, dict):
            continue
        verdict = str(part.get("verdict", "passed" if part.get("passed") else "failed"))
        why = not_judged.get(name, "") if isinstance(not_judged, dict) else ""
        earned = float(part.get("earned", 0.0) or 0.0)
        points = float(part.get("points", 0.0) or 0.0)
        earned_parts += earned
        points_parts += points
        rows.append((humanize(name), format_value(earned), format_value(points),
                     humanize(verdict) + (f" — {why}" if why else "")))
    whole = max(task_max - points_parts, 0.0)
    if whole > 1e-9:
        # rounded: the parts' points are sums of thirds and sevenths
        got = round(min(max(task_score - earned_parts, 0.0), whole), 4)
        rows.append(("the whole (every part right)", format_value(got), format_value(whole),
                     "given" if got >= whole - 1e-9 else "in part" if got > 0 else "not given"))
    return rows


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
