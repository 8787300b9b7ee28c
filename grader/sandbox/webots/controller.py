"""A stand-in for Webots' Python ``controller`` module, for the salamander's devices only.

A student's file does ``from controller import Robot`` exactly as in Webots; inside the
grader's child process this module is found first on ``sys.path``. It follows Webots'
documented behaviour where the sample can notice it:

- ``Robot.step(ms)`` sends the motor targets set since the last step, returns once the
  simulator has advanced ``ms`` (rounded up to whole 32 ms control steps), and returns
  -1, without advancing, once the run is over. ``ms`` must be an ``int``, as in Webots.
- A sensor read before ``enable()`` or before the first ``step`` gives NaN (GPS: three
  NaNs), as Webots does; reading a disabled sensor also prints Webots' error on stderr.
  An enabled sensor refreshes every ``samplingPeriod`` ms.
- ``Motor.setPosition`` with something that is not a real number raises ``TypeError``
  (Webots' ctypes layer does the same). A NaN, an infinity or an absurd value (beyond
  1e6 rad) is passed on; the grader ends the run with ``invalid_command`` naming the
  motor and the value. Values beyond a body joint's limits are clamped by the simulator,
  as Webots clamps them. ``setVelocity`` is accepted and remembered but has no effect:
  the simulated motors always use their maximum velocity.
- ``Robot.getDevice`` with an unknown name raises ``LookupError`` listing the valid names
  (Webots prints a warning and returns None, which fails later with a less clear error).
- ``Keyboard.getKey()`` always returns -1 (no key pressed): grading is unattended.

This is our own implementation of the public API; it shares no code with Webots.
"""

from __future__ import annotations

import math
import os
import sys

import _grader_link
import _grader_protocol as _proto

__all__ = ["GPS", "Device", "DistanceSensor", "Keyboard", "Motor", "Robot"]

MOTOR_NAMES = _proto.MOTOR_NAMES
DISTANCE_SENSOR_NAMES = ("ds_left", "ds_right")
GPS_NAME = "gps"
CONTROL_STEP_MS = 32
#: targets beyond this (rad) are rejected by the grader; noted here to point at the line
ABSURD_TARGET = 1.0e6
_NAN = float("nan")


def _student_location() -> str:
    """'file.py line N' of the innermost caller outside this folder (for messages)."""
    here = os.path.dirname(os.path.abspath(__file__))
    frame = sys._getframe()  # (not inspect: importing it costs every run 7 ms)
    while frame is not None:
        filename = frame.f_code.co_filename
        if os.path.dirname(os.path.abspath(filename)) != here:
            return f"{os.path.basename(filename)} line {frame.f_lineno}"
        frame = frame.f_back
    return "unknown location"


def _real_number(value: object, what: str) -> float:
    """Convert like Webots' ctypes ``c_double``: int, float or anything with ``__float__``."""
    if isinstance(value, (str, bytes, bytearray)) or value is None:
        raise TypeError(f"{what} must be a real number, not {type(value).__name__} ({value!r})")
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise TypeError(
            f"{what} must be a real number, not {type(value).__name__}"
        ) from None


class Device:
    """Base class of every device: it has a name (and, in Webots, a model)."""

    def __init__(self, name: str) -> None:
        self._name = name

    def getName(self) -> str:
        return self._name

    def getModel(self) -> str:
        return ""

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self._name!r}>"


class Motor(Device):
    """A position-controlled rotational motor (``motor_1``..``motor_6``, ``motor_leg_1``..4)."""

    ROTATIONAL = 0
    LINEAR = 1

    def __init__(self, name: str, index: int, min_position: float, max_position: float) -> None:
        super().__init__(name)
        self._index = index
        self._min = min_position
        self._max = max_position
        self._target = 0.0
        self._velocity = 10.0 if index < 6 else 20.0

    def setPosition(self, position: float) -> None:
        # the common case first, without building the error text: a plain, sane float
        # (NaN and infinities fail the comparison and take the checks below)
        if type(position) is float and -ABSURD_TARGET <= position <= ABSURD_TARGET:
            self._target = position
            return
        value = _real_number(position, f"Motor.setPosition() of {self._name!r}")
        if not math.isfinite(value) or abs(value) > ABSURD_TARGET:
            _robot_notes.append(
                f"{self._name}.setPosition({value!r}) at {_student_location()}"
            )
        self._target = value

    def getTargetPosition(self) -> float:
        return self._target

    def getMinPosition(self) -> float:
        return self._min

    def getMaxPosition(self) -> float:
        return self._max

    def setVelocity(self, velocity: float) -> None:
        value = _real_number(velocity, f"Motor.setVelocity() of {self._name!r}")
        if math.isnan(value):
            print(
                "Error: wb_motor_set_velocity() called with an invalid 'velocity' argument (NaN).",
                file=sys.stderr,
            )
            return
        self._velocity = value

    def getVelocity(self) -> float:
        return self._velocity

    def getMaxVelocity(self) -> float:
        return 10.0 if self._index < 6 else 20.0

    def getType(self) -> int:
        return Motor.ROTATIONAL


class _Sensor(Device):
    """Sampling-period bookkeeping shared by the sensors (times in whole milliseconds)."""

    _c_name = "sensor"
    _c_getter = "get_value"

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._period = 0
        self._next_ms = 0
        self._warned_disabled = False

    def enable(self, samplingPeriod: int) -> None:
        if not isinstance(samplingPeriod, int):
            raise TypeError(
                f"{type(self).__name__}.enable() needs an int sampling period in ms, "
                f"not {type(samplingPeriod).__name__}"
            )
        if samplingPeriod < 0:
            print(
                f"Error: wb_{self._c_name}_enable() called with negative sampling period.",
                file=sys.stderr,
            )
            return
        self._period = samplingPeriod
        self._next_ms = _clock_ms[0] + samplingPeriod

    def disable(self) -> None:
        self._period = 0

    def getSamplingPeriod(self) -> int:
        return self._period

    def _due(self, now_ms: int) -> bool:
        if self._period > 0 and now_ms >= self._next_ms:
            self._next_ms = now_ms + self._period
            return True
        return False

    def _check_enabled(self) -> None:
        if self._period <= 0 and not self._warned_disabled:
            self._warned_disabled = True
            print(
                f"Error: wb_{self._c_name}_{self._c_getter}() called for a disabled device "
                f"{self._name!r}! Please use: {self._name}.enable().",
                file=sys.stderr,
            )


class DistanceSensor(_Sensor):
    """An eye (``ds_left``, ``ds_right``): distance in metres, 0..0.7, 0.7 when nothing seen."""

    _c_name = "distance_sensor"

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._value = _NAN

    def getValue(self) -> float:
        self._check_enabled()
        return self._value

    def getMinValue(self) -> float:
        return 0.0

    def getMaxValue(self) -> float:
        return 0.7


class GPS(_Sensor):
    """World position of the head, metres; index 2 is the elevation."""

    _c_name = "gps"
    _c_getter = "get_values"
    LOCAL = 0
    WGS84 = 1

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._values = [_NAN, _NAN, _NAN]

    def getValues(self) -> list[float]:
        self._check_enabled()
        return list(self._values)

    def getCoordinateSystem(self) -> int:
        return GPS.LOCAL


class Keyboard:
    """The computer keyboard; nobody types during grading, so ``getKey()`` is always -1."""

    END = 312
    HOME = 313
    LEFT = 314
    UP = 315
    RIGHT = 316
    DOWN = 317
    PAGEUP = 366
    PAGEDOWN = 367
    NUMPAD_HOME = 375
    NUMPAD_LEFT = 376
    NUMPAD_UP = 377
    NUMPAD_RIGHT = 378
    NUMPAD_DOWN = 379
    NUMPAD_END = 382
    KEY = 0x0000FFFF
    SHIFT = 0x00010000
    CONTROL = 0x00020000
    ALT = 0x00040000

    def __init__(self, samplingPeriod: int | None = None) -> None:
        self._period = 0 if samplingPeriod is None else samplingPeriod

    def enable(self, samplingPeriod: int) -> None:
        self._period = samplingPeriod

    def disable(self) -> None:
        self._period = 0

    def getSamplingPeriod(self) -> int:
        return self._period

    def getKey(self) -> int:
        return -1


# module state shared by the devices of the one Robot
_clock_ms = [0]
_robot_notes: list[str] = []


class Robot:
    """The salamander. Only one may be created per controller process, as in Webots."""

    created: Robot | None = None

    def __init__(self) -> None:
        if Robot.created is not None:
            raise RuntimeError("only one Robot instance can be created per controller process")
        link = _grader_link.current
        if link is None:
            raise RuntimeError(
                "this 'controller' module is salamander-grader's stand-in for Webots; "
                "run your file with `salamander-grader run FILE --scenario NAME`"
            )
        Robot.created = self
        self._link = link
        self._time = 0.0
        self._warned_rounding = False
        self._motors = [
            Motor(name, i, link.min_positions[i], link.max_positions[i])
            for i, name in enumerate(MOTOR_NAMES)
        ]
        self._eyes = [DistanceSensor(name) for name in DISTANCE_SENSOR_NAMES]
        self._gps = GPS(GPS_NAME)
        self._devices: dict[str, Device] = {m.getName(): m for m in self._motors}
        self._devices.update({d.getName(): d for d in self._eyes})
        self._devices[GPS_NAME] = self._gps
        self._keyboard = Keyboard()
        self._warned_deprecated: set[str] = set()

    # -- devices ------------------------------------------------------------------------
    def getDevice(self, name: str) -> Device:
        try:
            return self._devices[name]
        except (KeyError, TypeError):
            valid = ", ".join(self._devices)
            raise LookupError(
                f"the salamander has no device named {name!r}; valid names: {valid}"
            ) from None

    def _deprecated(self, old: str, name: str) -> Device:
        if old not in self._warned_deprecated:
            self._warned_deprecated.add(old)
            print(
                f"DEPRECATION: Robot.{old} is deprecated, please use Robot.getDevice instead.",
                file=sys.stderr,
            )
        return self.getDevice(name)

    def getMotor(self, name: str) -> Motor:
        return self._deprecated("getMotor", name)  # type: ignore[return-value]

    def getDistanceSensor(self, name: str) -> DistanceSensor:
        return self._deprecated("getDistanceSensor", name)  # type: ignore[return-value]

    def getGPS(self, name: str) -> GPS:
        return self._deprecated("getGPS", name)  # type: ignore[return-value]

    def getNumberOfDevices(self) -> int:
        return len(self._devices)

    def getDeviceByIndex(self, index: int) -> Device:
        return list(self._devices.values())[index]

    def getKeyboard(self) -> Keyboard:
        return self._keyboard

    # -- time ---------------------------------------------------------------------------
    def getBasicTimeStep(self) -> float:
        return float(self._link.basic_time_step_ms)

    def getTime(self) -> float:
        return self._time

    def getName(self) -> str:
        return "salamander"

    def step(self, duration: int | None = None) -> int:
        if duration is None:
            duration = CONTROL_STEP_MS
        if not isinstance(duration, int):
            raise TypeError(
                f"Robot.step() needs an int number of milliseconds, not "
                f"{type(duration).__name__} ({duration!r}); Webots refuses it too"
            )
        if duration < 0:
            raise ValueError(f"Robot.step() called with a negative duration ({duration})")
        n_steps = max(1, -(-duration // CONTROL_STEP_MS))
        if n_steps * CONTROL_STEP_MS != duration and not self._warned_rounding:
            self._warned_rounding = True
            print(
                f"Warning: Robot.step({duration}): the grader steps in multiples of "
                f"{CONTROL_STEP_MS} ms; using {n_steps * CONTROL_STEP_MS} ms.",
                file=sys.stderr,
            )
        link = self._link
        if _robot_notes:
            link.send_text(_proto.NOTE, "; ".join(_robot_notes)[:2000])
            _robot_notes.clear()
        readings = link.step([m._target for m in self._motors], n_steps)
        if readings is None:
            return -1
        t, ds_left, ds_right, gx, gy, gz = readings
        self._time = t
        now_ms = round(t * 1000.0)
        _clock_ms[0] = now_ms
        left, right = self._eyes
        if left._due(now_ms):
            left._value = ds_left
        if right._due(now_ms):
            right._value = ds_right
        if self._gps._due(now_ms):
            self._gps._values = [gx, gy, gz]
        return 0

