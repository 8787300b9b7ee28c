"""What a task hands to the report writers: scores, diagnostics, numbers and plot data.

Pure data, no behaviour: a report writer renders these without knowing how the
scores were made, and a task builds them without knowing how they will be shown.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

Severity = Literal["error", "warning", "info"]
Status = Literal["passed", "partial", "failed", "error"]
CauseKind = Literal["slip", "source", "experiment", "prerequisite"]


@dataclass
class Cause:
    """What supports a finding's diagnosis, beyond the measurement itself.

    ``kind`` says where the support comes from: a typical ``slip`` whose predicted values
    match the measured ones, a ``source`` diagnostic (compiler, clang-tidy, the Python
    AST) on a line that computes the targets, an ``experiment`` (a run with one term
    replaced that makes the part pass), or a ``prerequisite`` finding that makes this
    one follow. ``summary`` is one sentence in the student's terms; ``evidence`` holds
    the numbers (or file, line and quoted source) behind it.
    """

    kind: CauseKind
    summary: str
    evidence: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "summary": self.summary, "evidence": self.evidence}


@dataclass
class Diagnostic:
    """One finding, machine-readable by ``code``, human-readable by ``message``.

    ``message`` speaks the handout's terms (which variable, which term, which sign);
    ``measured`` and ``expected`` carry the numbers behind it.
    """

    code: str
    message: str
    severity: Severity = "error"
    measured: dict[str, Any] = field(default_factory=dict)
    expected: dict[str, Any] = field(default_factory=dict)
    cause: Cause | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "code": self.code,
            "message": self.message,
            "severity": self.severity,
            "measured": self.measured,
            "expected": self.expected,
            "cause": self.cause.to_dict() if self.cause is not None else None,
        }


@dataclass
class Series:
    """One line on a plot: ``y`` against ``x``; ``role`` is "student", "reference" or "other"."""

    label: str
    x: np.ndarray
    y: np.ndarray
    role: Literal["student", "reference", "other"] = "student"


@dataclass
class Figure:
    """A plot for the report, described declaratively.

    ``kind`` is "timeseries" (``panels`` of series sharing the x axis) or "path"
    (top-down x-y path; ``shapes`` are arena outlines: dicts with ``kind`` "polygon"
    and ``xy`` as an (M, 2) list, or ``kind`` "line"/"water" likewise).
    """

    title: str
    kind: Literal["timeseries", "path"]
    panels: list[list[Series]] = field(default_factory=list)
    panel_titles: list[str] = field(default_factory=list)
    x_label: str = "time (s)"
    y_label: str = ""
    shapes: list[dict[str, Any]] = field(default_factory=list)
    caption: str = ""


@dataclass
class TaskResult:
    id: str
    title: str
    score: float
    max_score: float
    status: Status
    diagnostics: list[Diagnostic] = field(default_factory=list)
    metrics: dict[str, Any] = field(default_factory=dict)
    figures: list[Figure] = field(default_factory=list)
    #: one-paragraph explanation of what the task checks, for the report
    description: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "title": self.title,
            "score": round(float(self.score), 4),
            "max_score": float(self.max_score),
            "status": self.status,
            "diagnostics": [d.to_dict() for d in self.diagnostics],
            "metrics": self.metrics,
        }
