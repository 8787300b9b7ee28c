"""The body commands of a bench run fitted, with the reference's: what the body tasks'
components read (swim_body_wave and walk_body).

The reference is the handout's formula for the mode with the assignment's constants, or
the recorded trace a scenario names; it is aligned to the student's start phase, which
is not graded.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from grader.analysis.reference import Alignment, align, reference_for
from grader.analysis.waveform import BodyWave, fit_body
from grader.tasks.context import BODY, ScenarioRun, TaskContext
from grader.tasks.reference_source import trace_for

if TYPE_CHECKING:  # the configuration layer reads the tasks' specs: types only here
    from grader.config.model import Constants


@dataclass(frozen=True)
class BodyFit:
    run: ScenarioRun
    #: the times and the commanded targets after the settling time
    t: np.ndarray
    cmd: np.ndarray
    #: the six body commands fitted, and the reference's fitted the same way
    got: BodyWave
    expected: BodyWave
    #: the reference aligned to the commands' start phase
    aligned: Alignment
    #: where the reference comes from (the handout's formula or a recorded trace)
    source: str
    tol: dict[str, float]
    c: Constants

    @property
    def body(self) -> np.ndarray:
        return self.cmd[:, BODY]


def fit_bench(ctx: TaskContext, mode: int, run: ScenarioRun, t: np.ndarray,
              cmd: np.ndarray) -> BodyFit:
    """The bench run's body commands in ``mode`` against the reference."""
    c = ctx.assignment.constants
    ref = reference_for(c, mode, trace_for(run))
    expected = fit_body(t, ref.at(t)[:, :6], ref.frequency)
    got = fit_body(t, cmd[:, BODY])
    return BodyFit(run, t, cmd, got, expected, align(ref, t, cmd, slice(0, 6)), ref.source,
                   ctx.config.tolerances, c)
