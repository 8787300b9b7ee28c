"""The spine offset as a response to the eye readings, from bench runs with scripted eyes.

On the bench the eye readings are held constant for stretches of time; in each stretch
the body commands are a wave plus the offset. Fitting a sinusoid *and* a constant per
joint at the wave's frequency separates the two without needing whole cycles, so the
offset per joint can be read for each (left, right) reading and compared with the
handout's intent: zero when both eyes read 0.7, turning away (positive when the left
eye is nearer), growing with nearness, added on every body joint.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grader.analysis.waveform import estimate_frequency, fit_sine

EYE_RANGE = 0.7


@dataclass(frozen=True)
class EyeSegment:
    """One stretch of constant eye readings and the body offsets commanded during it."""

    t_start: float
    t_end: float
    left: float
    right: float
    #: offset per body joint (rad)
    offsets: np.ndarray

    @property
    def mean_offset(self) -> float:
        return float(np.mean(self.offsets))

    @property
    def side(self) -> str:
        """"left", "right" or "none": which eye sees the nearer obstacle."""
        if abs(self.left - self.right) < 1e-6:
            return "none"
        return "left" if self.left < self.right else "right"

    @property
    def nearness(self) -> float:
        """How much nearer than the range the obstacle is (m): 0.7 - the smaller reading."""
        return EYE_RANGE - min(self.left, self.right)


def eye_segments(t: np.ndarray, eyes: np.ndarray, body: np.ndarray, frequency: float,
                 *, skip_steps: int = 2, min_duration_s: float = 0.4,
                 after_s: float = 0.0, limit: float | None = None) -> list[EyeSegment]:
    """Stretches of constant readings (at least ``min_duration_s`` long, after ``after_s``).

    The command of step k+1 is the answer to the reading after step k, so each stretch's
    commands are taken one step later, after ``skip_steps`` more steps of hand-over.
    Samples at a joint limit (``limit``: the template clamps before sending) are left out
    of the fit, since a clamped wave would bias the offset toward zero.
    """
    n = len(t)
    change = np.any(np.abs(np.diff(eyes, axis=0)) > 1e-9, axis=1)
    starts = [0, *list(np.nonzero(change)[0] + 1)]
    ends = [*starts[1:], n]
    out = []
    for a, b in zip(starts, ends, strict=True):
        lo, hi = a + 1 + skip_steps, min(b + 1, n)
        lo = max(lo, int(np.searchsorted(t, after_s)))
        if hi - lo < 3 or t[hi - 1] - t[lo] < min_duration_s:
            continue
        tt = t[lo:hi]
        offsets = np.array([_offset(tt, body[lo:hi, j], frequency, limit)
                            for j in range(body.shape[1])])
        out.append(EyeSegment(float(t[lo]), float(t[hi - 1]), float(eyes[a, 0]),
                              float(eyes[a, 1]), offsets))
    return out


def wave_frequency(t: np.ndarray, body: np.ndarray) -> float:
    """The body wave's frequency in a run whose offset steps with the eyes.

    Estimated on the step-to-step differences: an offset step becomes one short spike
    (spread over all frequencies) instead of a slow square wave that could outweigh a
    small wave.
    """
    if len(t) < 10:
        return 0.0
    return estimate_frequency(t[1:], np.diff(body, axis=0))


def _offset(t: np.ndarray, y: np.ndarray, frequency: float, limit: float | None) -> float:
    keep = np.abs(y) < limit - 1e-6 if limit else np.ones(len(y), bool)
    if int(keep.sum()) < max(6, len(y) // 3):
        keep = np.ones(len(y), bool)
    return fit_sine(t[keep], y[keep], frequency).offset
