"""Scripted sensor readings as functions of simulated time.

A scenario file writes a reading as a constant, as piecewise-constant ``steps`` or as
piecewise-linear ``linear`` points; :func:`signal_from_spec` turns it into a small
picklable callable, and :func:`to_sensor_script` builds the world's ``SensorScript``
from a scenario's sensors. This is the only place that conversion happens.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from grader.config.model import SensorScriptConfig


@dataclass(frozen=True)
class Signal:
    """``kind`` "constant", "steps" (value of the last point at or before t) or "linear"."""

    kind: str
    times: tuple[float, ...]
    values: tuple[float, ...]

    def __call__(self, t: float) -> float:
        if self.kind == "constant":
            return self.values[0]
        if self.kind == "steps":
            idx = int(np.searchsorted(self.times, t + 1e-9, side="right")) - 1
            return self.values[max(idx, 0)]
        return float(np.interp(t, self.times, self.values))

    def sample(self, t: np.ndarray) -> np.ndarray:
        return np.array([self(float(x)) for x in t])


def signal_from_spec(spec: Any) -> Signal:
    """Build a :class:`Signal` from a schema-valid spec (number or steps/linear mapping)."""
    if isinstance(spec, int | float):
        return Signal("constant", (0.0,), (float(spec),))
    kind = "steps" if "steps" in spec else "linear"
    points = sorted((float(t), float(v)) for t, v in spec[kind])
    return Signal(kind, tuple(p[0] for p in points), tuple(p[1] for p in points))


@dataclass(frozen=True)
class EyesFunction:
    left: Signal
    right: Signal

    def __call__(self, t: float) -> tuple[float, float]:
        return (self.left(t), self.right(t))


@dataclass(frozen=True)
class GpsFunction:
    x: Signal
    y: Signal
    z: Signal

    def __call__(self, t: float) -> tuple[float, float, float]:
        return (self.x(t), self.y(t), self.z(t))


def to_sensor_script(cfg: SensorScriptConfig | None) -> Any:
    """The world's ``SensorScript`` for ``cfg`` (None when nothing is scripted)."""
    if cfg is None or (cfg.eyes is None and cfg.gps is None):
        return None
    from grader.world.sensors import SensorScript  # the physics layer's own type

    return SensorScript(eyes=cfg.eyes, gps=cfg.gps)
