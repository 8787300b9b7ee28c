"""The recorded reference trace a scenario names, loaded once per process."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from grader.analysis.reference import TraceReference, load_trace
from grader.tasks.context import ScenarioRun


@lru_cache(maxsize=16)
def _load(path: Path, frequency: float) -> TraceReference:
    return load_trace(path, frequency)


def trace_for(run: ScenarioRun, frequency: float | None = None) -> TraceReference | None:
    """The scenario's trace (TraceError if malformed), or None to use the formulas."""
    path = run.scenario.reference_trace
    if path is None:
        return None
    from grader.analysis.waveform import estimate_frequency

    trace = _load(path, 1.0)
    f = frequency or estimate_frequency(trace.t, trace.targets[:, :6]) or 1.0
    return TraceReference(trace.path, trace.t, trace.targets, f)
