"""Reference motor commands: the handout's formulas with the assignment's constants, or a
recorded trace (CSV) that a scenario names.

Formulas (``i`` = joint index 0..5, legs 6..9, ``phase`` decreasing by
``2*pi*FREQUENCY*CONTROL_STEP/1000`` per control step):

* swim body  ``SWIM_AMPL * ((i/L + b)/(1 + b)) * sin(2*pi*i/L + phase)``
* swim legs  ``phase - fmod(phase, 2*pi)``
* walk body  ``WALK_AMPL * profile[i] * sin(phase)``
* walk legs  ``[phase, phase + pi, phase + pi, phase]`` (the sample's trot)

A student's global phase (where ``phase`` starts, what the mode hand-over sets it to)
is not graded, so comparisons align the reference to the student's commands first
(:func:`align`).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from grader.world.recording import MOTOR_NAMES, N_MOTORS, SWIM, WALK

if TYPE_CHECKING:  # the configuration layer reads the tasks' specs: types only here
    from grader.config.model import Constants

TRACE_COLUMNS = ("time", *MOTOR_NAMES)


class TraceError(ValueError):
    """A malformed reference trace; the text names the file and line."""


def swim_targets(c: Constants, phase: np.ndarray) -> np.ndarray:
    phase = np.asarray(phase, float)
    out = np.empty((len(phase), N_MOTORS))
    for i in range(6):
        envelope = (i / c.L + c.b) / (1 + c.b)
        out[:, i] = c.SWIM_AMPL * envelope * np.sin(2 * math.pi * i / c.L + phase)
    out[:, 6:] = (phase - np.fmod(phase, 2 * math.pi))[:, None]
    return out


def walk_targets(c: Constants, phase: np.ndarray) -> np.ndarray:
    phase = np.asarray(phase, float)
    out = np.empty((len(phase), N_MOTORS))
    for i in range(6):
        out[:, i] = c.WALK_AMPL * c.WALK_BODY_PROFILE[i] * np.sin(phase)
    out[:, 6] = phase
    out[:, 7] = phase + math.pi
    out[:, 8] = phase + math.pi
    out[:, 9] = phase
    return out


@dataclass(frozen=True)
class FormulaReference:
    """The handout's formulas in one mode; ``shift`` is the starting phase (rad)."""

    constants: Constants
    mode: int

    @property
    def frequency(self) -> float:
        return self.constants.FREQUENCY

    def at(self, t: np.ndarray, shift: float | np.ndarray = 0.0) -> np.ndarray:
        """The targets at times ``t`` (N, 10); ``shift``: one phase, or one per time."""
        phase = shift - 2 * math.pi * self.constants.FREQUENCY * np.asarray(t, float)
        return swim_targets(self.constants, phase) if self.mode == SWIM else walk_targets(
            self.constants, phase)

    def turns_per_cycle(self, column: int) -> float:
        """Full turns per wave cycle of target ``column`` (legs: -1, as phase decreases)."""
        return -1.0 if column >= 6 else 0.0

    @property
    def source(self) -> str:
        return f"handout formulas ({'swim' if self.mode == SWIM else 'walk'} mode)"


@dataclass(frozen=True)
class TraceReference:
    """A recorded trace: time and the 10 targets; ``shift`` is a phase at ``frequency``.

    Outside its time span the trace repeats cycle by cycle (the legs a whole number of
    turns further on each cycle): aligning it to a student's phase moves it by up to one
    period, and a trace as long as the scenario must not then run out and hold its last
    row (that alone would fail a correct controller's pointwise match).
    """

    path: Path
    t: np.ndarray
    targets: np.ndarray
    frequency: float

    def at(self, t: np.ndarray, shift: float | np.ndarray = 0.0) -> np.ndarray:
        """The targets at times ``t`` (N, 10); ``shift``: one phase, or one per time."""
        dt = shift / (2 * math.pi * self.frequency) if self.frequency > 0 else 0.0
        q = np.asarray(t, float) + dt
        t0, t1 = float(self.t[0]), float(self.t[-1])
        period = 1.0 / self.frequency if self.frequency > 0 else math.inf
        if period > t1 - t0:
            # shorter than one cycle: nothing to repeat
            return np.column_stack([np.interp(q, self.t, self.targets[:, j])
                                    for j in range(N_MOTORS)])
        # whole cycles to move each query back into the span (negative: forward)
        cycles = np.where(q > t1, np.ceil((q - t1) / period),
                          np.where(q < t0, -np.ceil((t0 - q) / period), 0.0))
        inside = q - cycles * period

        def cell(j: int, x: np.ndarray | float) -> np.ndarray:
            return np.interp(x, self.t, self.targets[:, j])

        out = np.empty((len(q), N_MOTORS))
        for j in range(N_MOTORS):
            # per cycle a body joint comes back; a leg is whole turns further on
            out[:, j] = cell(j, inside) + cycles * 2 * math.pi * self.turns_per_cycle(j)
        return out

    def turns_per_cycle(self, column: int) -> float:
        """Full turns per cycle of target ``column``: its mean over the trace, rounded.

        Whole turns, because over a trace of a few cycles the count of a parked leg's
        quick turns depends on where the recording starts (3 or 4 in 3.5 cycles).
        """
        span = float(self.t[-1] - self.t[0])
        if span <= 0 or self.frequency <= 0:
            return 0.0
        turns = float(self.targets[-1, column] - self.targets[0, column]) / (2 * math.pi)
        return float(round(turns / (span * self.frequency)))

    @property
    def source(self) -> str:
        return f"recorded trace {self.path.name}"


Reference = FormulaReference | TraceReference


def load_trace(path: str | Path, frequency: float) -> TraceReference:
    """Read a CSV trace (header ``time,motor_1,...,motor_leg_4``; seconds and radians)."""
    p = Path(path)
    try:
        with p.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise TraceError(f"{p}: cannot read the reference trace ({exc.strerror or exc})") from None
    if not rows:
        raise TraceError(f"{p}: the reference trace is empty")
    header = tuple(h.strip() for h in rows[0])
    if header != TRACE_COLUMNS:
        raise TraceError(f"{p}, line 1: expected the header {','.join(TRACE_COLUMNS)}, "
                         f"got {','.join(header)}")
    data = []
    for lineno, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(TRACE_COLUMNS):
            raise TraceError(f"{p}, line {lineno}: expected {len(TRACE_COLUMNS)} values, "
                             f"got {len(row)}")
        values = []
        for name, cell in zip(TRACE_COLUMNS, row, strict=True):
            try:
                v = float(cell)
            except ValueError:
                raise TraceError(f"{p}, line {lineno}, column {name}: expected a number, "
                                 f"got {cell.strip()!r}") from None
            if not math.isfinite(v):
                raise TraceError(f"{p}, line {lineno}, column {name}: {cell.strip()} "
                                 "is not finite")
            values.append(v)
        if data and values[0] <= data[-1][0]:
            raise TraceError(f"{p}, line {lineno}: time {values[0]} does not increase "
                             f"(previous {data[-1][0]})")
        data.append(values)
    if len(data) < 2:
        raise TraceError(f"{p}: a reference trace needs at least two rows of data")
    arr = np.array(data)
    return TraceReference(p, arr[:, 0], arr[:, 1:], frequency)


@dataclass(frozen=True)
class Alignment:
    shift: float
    reference: np.ndarray
    nrmse: float


def align(ref: Reference, t: np.ndarray, y: np.ndarray, columns: list[int] | slice) -> Alignment:
    """Shift ``ref`` (a phase, rad) to best match ``y`` on ``columns``; return it aligned.

    The match ignores each column's mean (an offset is judged elsewhere).

    ``y`` is (N, 10). A grid of 2-degree steps then a local refinement: deterministic.
    """
    # constant offsets (spine_offset) are the obstacle task's business, not the wave's
    y_sel = y[:, columns] - y[:, columns].mean(axis=0)

    def err_of(r: np.ndarray) -> float:
        return float(np.mean((y_sel - (r - r.mean(axis=0))) ** 2))

    def err(shift: float) -> float:
        return err_of(ref.at(t, shift)[:, columns])

    grid = np.linspace(0, 2 * math.pi, 180, endpoint=False)
    # the references at every grid shift in one call (``at`` is elementwise in the
    # shift, so each block is what ``at(t, shift)`` gives), each error as ``err`` takes it
    n = len(t)
    blocks = ref.at(np.tile(np.asarray(t, float), len(grid)), np.repeat(grid, n))[:, columns]
    errors = np.array([err_of(blocks[k * n:(k + 1) * n]) for k in range(len(grid))])
    k = int(np.argmin(errors))
    best, best_err = float(grid[k]), float(errors[k])
    step = grid[1] - grid[0]
    for _ in range(20):
        step /= 2
        # min() keeps the first of equal errors: the same order, best's error known
        lower, upper = best - step, best + step
        candidates = ((lower, err(lower)), (best, best_err), (upper, err(upper)))
        best, best_err = min(candidates, key=lambda c: c[1])
    full = ref.at(t, best)
    r = full[:, columns] - full[:, columns].mean(axis=0)
    denom = float(np.sqrt(np.mean((r - r.mean(axis=0)) ** 2)))
    nrmse = float(np.sqrt(np.mean((y_sel - r) ** 2))) / denom if denom > 0 else math.inf
    return Alignment(best % (2 * math.pi), full, nrmse)


def reference_for(constants: Constants, mode: int, trace: TraceReference | None) -> Reference:
    return trace if trace is not None else FormulaReference(constants, mode)


__all__ = ["SWIM", "WALK", "Alignment", "FormulaReference", "TraceError", "TraceReference",
           "align", "load_trace", "reference_for", "swim_targets", "walk_targets"]
