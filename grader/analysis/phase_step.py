"""What a wrong wave frequency says about the phase update, aliasing included.

The commands are sampled once per control step, so a phase that moves by more than pi
per step shows at an aliased frequency, and may even seem to run the other way: a phase
advanced in degrees (``FREQUENCY*360`` in place of ``FREQUENCY*2*pi``, 57 times the
step) looks like a wave of a few hertz running backward. Each typical slip in
``phase -= FREQUENCY*2*pi*CONTROL_STEP/1000`` multiplies the step by a known factor;
the one whose sampled (aliased) frequency is the measured one names the slip, and says
whether the apparent direction is the true one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: factor on the handout's phase step -> what in the phase update gives it
SLIPS: tuple[tuple[float, str], ...] = (
    (180 / math.pi, "the phase advances in degrees, not radians (FREQUENCY*360 in place of "
                    "FREQUENCY*2*pi): the step is 57.3 times too big"),
    (1000.0, "CONTROL_STEP is not divided by 1000 (milliseconds, not seconds): the step is "
             "1000 times too big"),
    (1 / (2 * math.pi), "the 2*pi is missing from the phase update: the step is 2*pi times "
                        "too small"),
    (2.0, "the phase moves twice as fast as FREQUENCY*2*pi*CONTROL_STEP/1000 (2*phase inside "
          "sin(), or the update done twice per step)"),
    (0.5, "the phase moves half as fast as FREQUENCY*2*pi*CONTROL_STEP/1000"),
)


@dataclass(frozen=True)
class PhaseSlip:
    #: the factor on the handout's phase step
    factor: float
    #: what in the phase update gives it, in the handout's terms
    cause: str
    #: the frequency this slip shows at, sampled every control step (Hz)
    seen_hz: float
    #: True when sampling makes the wave seem to run the other way
    reverses: bool


def sampled(step_rad: float, dt: float) -> tuple[float, bool]:
    """The frequency (Hz) a phase moving ``step_rad`` per sample of ``dt`` shows at, and
    whether it seems to move the other way."""
    wrapped = (step_rad + math.pi) % (2 * math.pi) - math.pi
    return abs(wrapped) / (2 * math.pi * dt), (wrapped * step_rad) < 0


def explain(measured_hz: float, expected_hz: float, dt: float, tol_rel: float
            ) -> PhaseSlip | None:
    """The typical slip whose sampled frequency is ``measured_hz``, or None."""
    if expected_hz <= 0 or dt <= 0:
        return None
    step = 2 * math.pi * expected_hz * dt
    for factor, cause in SLIPS:
        seen, reverses = sampled(factor * step, dt)
        if abs(measured_hz - seen) <= tol_rel * max(seen, expected_hz) / 2:
            return PhaseSlip(factor, cause, seen, reverses)
    return None
