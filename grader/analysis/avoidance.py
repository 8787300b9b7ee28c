"""The spine offset as a response to the eye readings, from bench runs with scripted eyes.

On the bench the eye readings are held constant for stretches of time; in each stretch
the body commands are the controller's wave plus the offset. The offset is the change
of the body commands that seeing something makes: the commands of the run with
obstacles in sight minus those of the *same controller seeing nothing at the same
phase*, which is the bench run in the same mode with the eyes clear, row for row (both
start at t = 0 in one mode, so their phases agree as long as the controller's phase
depends only on its steps; that is checked on the rows where both see nothing). Only
samples where neither command sits at a joint limit are used: the template clamps
before sending, and a clamped sample hides the offset. This charges nothing for a wrong
wave (frozen, too large, clipped): the wave is graded where it is checked.

When no such baseline fits (no clear run as long, or a controller whose commands depend
on more than its steps), the offset is read by fitting a sinusoid and a constant per
joint at the wave's frequency, again leaving out clamped samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grader.analysis.waveform import estimate_frequency, fit_sine

#: commands this close to a joint limit (rad) count as clamped
CLAMP_MARGIN_RAD = 1e-6
#: a baseline agrees with a run on its clear rows within this (rad)
BASELINE_MATCH_RAD = 1e-6
#: a fitted offset from a stretch with this share of its commands at the limits is the
#: limit's, not the law's
PINNED_FIT_SHARE = 0.5


@dataclass(frozen=True)
class EyeSegment:
    """One stretch of constant eye readings and the body offsets commanded during it."""

    t_start: float
    t_end: float
    left: float
    right: float
    #: offset per body joint (rad); NaN for a joint at its limit throughout the stretch
    offsets: np.ndarray
    #: the reading of an eye that sees nothing, in this run
    open_reading: float
    #: how the offset was measured: "baseline" (against the clear run) or "fit"
    method: str = "fit"
    #: the frequency of the body wave the fit separated the offset from (Hz)
    wave_hz: float = 0.0
    #: share of the stretch's body commands (rows x joints) at a joint limit
    clamped_share: float = 0.0

    @property
    def pinned(self) -> bool:
        """Whether the offset could not be measured whole: every joint at its limit
        throughout, or read by the fit from commands mostly at the limits (a law
        pinned there shows the limit, not its own value)."""
        if not bool(np.any(self.measured)):
            return True
        return self.method == "fit" and self.clamped_share >= PINNED_FIT_SHARE

    @property
    def mean_offset(self) -> float:
        """Over the joints that could be measured."""
        return float(np.nanmean(self.offsets))

    @property
    def measured(self) -> np.ndarray:
        """Which joints' offsets could be measured (not clamped throughout)."""
        return ~np.isnan(self.offsets)

    @property
    def side(self) -> str:
        """"left", "right" or "none": which eye sees the nearer obstacle."""
        if abs(self.left - self.right) < 1e-6:
            return "none"
        return "left" if self.left < self.right else "right"

    @property
    def nearness(self) -> float:
        """How much nearer than open space the obstacle is (m): open - the smaller reading."""
        return self.open_reading - min(self.left, self.right)

    @property
    def clear(self) -> bool:
        """Both eyes read what they read in open space."""
        return min(self.left, self.right) >= self.open_reading - 1e-9


def _stretches(t: np.ndarray, eyes: np.ndarray, skip_steps: int, min_duration_s: float,
               after_s: float) -> list[tuple[int, int, int]]:
    """(first reading row, first command row, end row) of each stretch long enough.

    The command of step k+1 is the answer to the reading after step k, so each stretch's
    commands are taken one step later, after ``skip_steps`` more steps of hand-over.
    """
    n = len(t)
    change = np.any(np.abs(np.diff(eyes, axis=0)) > 1e-9, axis=1)
    starts = [0, *list(np.nonzero(change)[0] + 1)]
    ends = [*starts[1:], n]
    out = []
    first = int(np.searchsorted(t, after_s))
    for a, b in zip(starts, ends, strict=True):
        lo, hi = max(a + 1 + skip_steps, first), min(b + 1, n)
        if hi - lo < 3 or t[hi - 1] - t[lo] < min_duration_s:
            continue
        out.append((a, lo, hi))
    return out


def baseline_fits(t: np.ndarray, eyes: np.ndarray, body: np.ndarray, baseline: np.ndarray,
                  open_reading: float) -> bool:
    """Whether ``baseline`` (clear run, row for row) is this controller at the same phase.

    Checked on the rows (after the first) where this run sees nothing too.
    """
    n = min(len(body), len(baseline))
    if n < 3:
        return False
    clear = np.all(eyes[:n] >= open_reading - 1e-9, axis=1)
    # a command row answers the reading one row earlier
    rows = np.nonzero(np.concatenate([[False, False], clear[1:n - 1]]))[0]
    if len(rows) < 3:
        return False
    return float(np.max(np.abs(body[rows] - baseline[rows]))) <= BASELINE_MATCH_RAD


def eye_segments(t: np.ndarray, eyes: np.ndarray, body: np.ndarray, frequency: float,
                 *, open_reading: float, baseline: np.ndarray | None = None,
                 skip_steps: int = 2, min_duration_s: float = 0.4, after_s: float = 0.0,
                 limit: float | None = None) -> list[EyeSegment]:
    """The stretches of constant readings (at least ``min_duration_s`` long, after
    ``after_s``) and the offset per joint in each.

    ``baseline`` is the body commands of the clear run in the same mode (see the module
    docstring); used where it covers a stretch and fits the run, else the fit is.
    """
    use_baseline = baseline is not None and baseline_fits(t, eyes, body, baseline,
                                                          open_reading)
    out = []
    for a, lo, hi in _stretches(t, eyes, skip_steps, min_duration_s, after_s):
        offsets = None
        if use_baseline and baseline is not None and hi <= len(baseline):
            offsets = _against_baseline(body[lo:hi], baseline[lo:hi], limit)
        method = "baseline"
        if offsets is None:
            method = "fit"
            tt = t[lo:hi]
            offsets = np.array([_offset(tt, body[lo:hi, j], frequency, limit)
                                for j in range(body.shape[1])])
        clamped = (float(np.mean(np.abs(body[lo:hi]) >= limit - CLAMP_MARGIN_RAD))
                   if limit else 0.0)
        out.append(EyeSegment(float(t[lo]), float(t[hi - 1]), float(eyes[a, 0]),
                              float(eyes[a, 1]), offsets, open_reading, method, frequency,
                              clamped))
    return out


def _against_baseline(body: np.ndarray, base: np.ndarray, limit: float | None
                      ) -> np.ndarray | None:
    """Mean change per joint over the rows where neither command is clamped (NaN for a
    joint clamped throughout); None when no joint can be measured."""
    out = np.full(body.shape[1], np.nan)
    for j in range(body.shape[1]):
        keep = np.ones(len(body), bool)
        if limit:
            keep = (np.abs(body[:, j]) < limit - CLAMP_MARGIN_RAD) & (
                np.abs(base[:, j]) < limit - CLAMP_MARGIN_RAD)
        if int(keep.sum()) >= 3:
            out[j] = float(np.mean(body[keep, j] - base[keep, j]))
    return None if bool(np.all(np.isnan(out))) else out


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
    keep = np.abs(y) < limit - CLAMP_MARGIN_RAD if limit else np.ones(len(y), bool)
    if int(keep.sum()) < max(6, len(y) // 3):
        keep = np.ones(len(y), bool)
    return fit_sine(t[keep], y[keep], frequency).offset
