"""Sinusoid fitting of motor commands: amplitude, frequency, phase and offset per joint.

Pointwise error against a reference says *that* a wave is wrong; a fit says *which
term* is: the frequency (the phase update), the amplitude (SWIM_AMPL / WALK_AMPL), the
phase lag between neighbouring joints (the ``(2*pi/L)*i`` term: its sign is the
direction of travel, its size the wavelength) and the amplitude across joints (the
``(i/L + b)/(1 + b)`` envelope). Model for one joint: ``y = offset + A sin(2*pi*f*t + theta)``.
With the handout's ``sin(2*pi*i/L + phase)`` and ``phase`` decreasing, ``theta`` falls
by ``2*pi/L`` from one joint to the next, so a positive lag means head-to-tail travel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from grader.analysis.median import median


@dataclass(frozen=True)
class SineFit:
    frequency: float
    amplitude: float
    #: theta in y = offset + A sin(2*pi*f*t + theta), in (-pi, pi]
    phase: float
    offset: float
    #: RMS of what the sinusoid does not explain
    residual_rms: float
    #: RMS of the signal about its mean
    signal_rms: float

    @property
    def phasor(self) -> complex:
        return self.amplitude * complex(math.cos(self.phase), math.sin(self.phase))


def wrap(angle: np.ndarray | float) -> np.ndarray:
    """Angle(s) wrapped into [-pi, pi)."""
    return (np.asarray(angle, dtype=float) + np.pi) % (2 * np.pi) - np.pi


def _design(t: np.ndarray, frequency: float) -> np.ndarray:
    w = 2 * math.pi * frequency
    return np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])


def fit_sine(t: np.ndarray, y: np.ndarray, frequency: float) -> SineFit:
    """Least-squares fit of ``offset + A sin(2*pi*f*t + theta)`` at a given frequency."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    if frequency <= 0:
        mean = float(np.mean(y))
        rms = float(np.sqrt(np.mean((y - mean) ** 2)))
        return SineFit(0.0, 0.0, 0.0, mean, rms, rms)
    X = _design(t, frequency)
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    a, b, c = (float(v) for v in coef)
    resid = y - X @ coef
    return SineFit(
        frequency=float(frequency),
        amplitude=math.hypot(a, b),
        phase=math.atan2(b, a),
        offset=c,
        residual_rms=float(np.sqrt(np.mean(resid**2))),
        signal_rms=float(np.sqrt(np.mean((y - y.mean()) ** 2))),
    )


#: most sample-by-frequency products :func:`_explained` holds at once (memory bound)
_CHUNK = 1 << 20
#: below these, a frequency is left to np.linalg.lstsq: the Gram determinant of the
#: columns sin, cos, 1 over the product of its diagonal (1: orthogonal columns), and a
#: column's squared norm over the largest's. Above both, the smallest singular value of
#: the columns is at least 2e-8 of the largest: far above the solver's rank cut-off
#: (about 1e-13 of it), where it finds full rank and the same projection.
_WEAK = 1e-6
_SMALL = 1e-8


def _explained(t: np.ndarray, Y: np.ndarray, freqs: np.ndarray) -> np.ndarray:
    """Power explained by a sinusoid + offset at each frequency, summed over columns.

    That is ``||P Yc||^2`` for the projection ``P`` onto ``span{sin, cos, 1}`` and the
    columns ``Yc`` of ``Y`` about their means, computed for all frequencies at once:
    ``Yc`` has no part along ``1``, so ``P Yc`` is its projection onto the sine and
    cosine taken about their own means, a 2x2 system per frequency, solved in closed
    form. Time is counted from the first sample (the same span, a smaller argument). A
    frequency where the three columns are far from independent (sampled at the sine's
    zeros, a frequency near 0), where a least-squares solver may find them of lower rank
    and drop one, is left to that solver, as each frequency once was.
    """
    Yc = Y - Y.mean(axis=0)
    tc = t - t[0]
    freqs = np.asarray(freqs, float)
    out = np.empty(len(freqs))
    rows = max(1, _CHUNK // max(len(t), 1))
    for start in range(0, len(freqs), rows):
        f = freqs[start:start + rows]
        arg = (2 * math.pi * f)[:, None] * tc[None, :]
        S = np.sin(arg)
        C = np.cos(arg)
        ms = S.mean(axis=1)
        mc = C.mean(axis=1)
        S -= ms[:, None]
        C -= mc[:, None]
        ss = np.einsum("kn,kn->k", S, S)
        cc = np.einsum("kn,kn->k", C, C)
        sc = np.einsum("kn,kn->k", S, C)
        bs = S @ Yc
        bc = C @ Yc
        det = ss * cc - sc * sc
        with np.errstate(divide="ignore", invalid="ignore"):
            power = np.sum(cc[:, None] * bs * bs - 2 * sc[:, None] * bs * bc
                           + ss[:, None] * bc * bc, axis=1) / det
        # far from dependent (then a least-squares solver finds full rank and this is its
        # projection): the Gram matrix of the raw columns sin, cos, 1 (its determinant is
        # n * det, the means taken out) against the product of its diagonal, and no
        # column small beside another
        n = float(len(t))
        g_ss = ss + n * ms * ms
        g_cc = cc + n * mc * mc
        largest = np.maximum(np.maximum(g_ss, g_cc), n)
        weak = ~((det > _WEAK * g_ss * g_cc) & (np.minimum(g_ss, g_cc) > _SMALL * largest)
                 & np.isfinite(power))
        for k in np.flatnonzero(weak):
            X = _design(t, float(f[k]))
            coef, *_ = np.linalg.lstsq(X, Yc, rcond=None)
            power[k] = float(np.sum((X @ coef) ** 2))
        out[start:start + rows] = power
    return out


#: the refinement around the coarse grid's best: rounds of a grid of this many points
#: across the bracket, each keeping the two steps around its best (1/32 of the bracket):
#: after 4 rounds 2e-6 of a coarse step, in 4 batched evaluations
ZOOM_POINTS = 65
ZOOM_ROUNDS = 4


def estimate_frequency(t: np.ndarray, Y: np.ndarray, f_min: float = 0.2,
                       f_max: float | None = None) -> float:
    """The frequency (Hz) of the sinusoid that best explains all columns of ``Y`` together.

    A coarse grid (resolution well below one cycle over the window) then finer grids
    around its best (:data:`ZOOM_ROUNDS`); deterministic. Returns 0 when the signals do
    not move.
    """
    t = np.asarray(t, float)
    Y = np.asarray(Y, float).reshape(len(t), -1)
    # tasks fit the same commands more than once (a bench run feeds several): by content
    return _frequency_of(t.tobytes(), Y.tobytes(), Y.shape[1], f_min, f_max)


@lru_cache(maxsize=16)
def _frequency_of(t_bytes: bytes, y_bytes: bytes, columns: int, f_min: float,
                  f_max: float | None) -> float:
    """:func:`estimate_frequency` of the arrays these bytes hold (float64)."""
    t = np.frombuffer(t_bytes)
    Y = np.frombuffer(y_bytes).reshape(len(t), columns)
    if len(t) < 8 or float(np.max(np.std(Y, axis=0))) < 1e-9:
        return 0.0
    dt = median(np.diff(t))
    nyquist = 0.5 / dt
    f_max = min(f_max or nyquist * 0.95, nyquist * 0.95)
    span = t[-1] - t[0]
    step = 1.0 / (8 * span)
    grid = np.arange(f_min, f_max, step)
    power = _explained(t, Y, grid)
    k = int(np.argmax(power))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    for _ in range(ZOOM_ROUNDS):  # each round: the bracket around the best of a finer grid
        fine = np.linspace(lo, hi, ZOOM_POINTS)
        j = int(np.argmax(_explained(t, Y, fine)))
        lo, hi = fine[max(j - 1, 0)], fine[min(j + 1, ZOOM_POINTS - 1)]
    return float((lo + hi) / 2)


@dataclass(frozen=True)
class BodyWave:
    """Fits of the six body joints at their common frequency, and what follows from them."""

    frequency: float
    joints: tuple[SineFit, ...]

    @property
    def amplitudes(self) -> np.ndarray:
        return np.array([j.amplitude for j in self.joints])

    @property
    def offsets(self) -> np.ndarray:
        return np.array([j.offset for j in self.joints])

    @property
    def phases(self) -> np.ndarray:
        return np.array([j.phase for j in self.joints])

    @property
    def lags(self) -> np.ndarray:
        """Phase lag of joint i+1 behind joint i (rad, wrapped); > 0: travels head to tail."""
        p = self.phases
        return np.asarray(wrap(p[:-1] - p[1:]))

    @property
    def mean_lag(self) -> float:
        """Circular mean of the neighbour lags over joints that move (rad)."""
        amps = self.amplitudes
        weights = np.minimum(amps[:-1], amps[1:])
        if float(weights.sum()) <= 0:
            return 0.0
        return float(np.angle(np.sum(weights * np.exp(1j * self.lags))))

    @property
    def wavelength_joints(self) -> float:
        """Wavelength in joint indices (the handout's L): 2*pi / |mean lag|; inf for none."""
        lag = abs(self.mean_lag)
        return 2 * math.pi / lag if lag > 1e-9 else math.inf

    @property
    def envelope(self) -> np.ndarray:
        """Amplitudes divided by their mean (the shape of the amplitude along the body)."""
        amps = self.amplitudes
        m = float(amps.mean())
        return amps / m if m > 0 else np.zeros_like(amps)


def fit_body(t: np.ndarray, body: np.ndarray, frequency: float | None = None) -> BodyWave:
    """Fit all body columns at ``frequency`` (estimated from them all when None)."""
    f = estimate_frequency(t, body) if frequency is None else frequency
    return BodyWave(f, tuple(fit_sine(t, body[:, i], f) for i in range(body.shape[1])))


def normalised_rms_error(y: np.ndarray, ref: np.ndarray) -> float:
    """RMS(y - ref) / RMS(ref about its mean) over all columns (inf when ref is flat)."""
    denom = float(np.sqrt(np.mean((ref - ref.mean(axis=0)) ** 2)))
    if denom <= 0:
        return math.inf
    return float(np.sqrt(np.mean((y - ref) ** 2))) / denom
