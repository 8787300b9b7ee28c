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
#: the Robot node's name in salamander.wbt (the proto's default ``name``)
ROBOT_NAME = "Salamander"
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

    def __init__(self, name: str, index: int, min_position: float, max_position: float,
                 max_velocity: float, commands: list[float]) -> None:
        """``commands``: the robot's 20 numbers of the next STEP frame (10 targets, then
        10 velocities); this motor writes its own two, so that a step sends them as
        they are, without gathering them."""
        super().__init__(name)
        self._index = index
        self._min = min_position
        self._max = max_position
        self._max_velocity = max_velocity
        self._commands = commands
        commands[index] = 0.0
        # motor.c: velocity = max_velocity when the motor is configured
        commands[_proto.N_MOTORS + index] = max_velocity

    def setPosition(self, position: float) -> None:
        # the common case first: a plain float that is not NaN
        if type(position) is float and position == position:
            self._commands[self._index] = position
            return
        value = _real_number(position, f"Motor.setPosition() of {self._name!r}")
        if value != value:  # NaN: ignored, as motor.c ignores it; the target stays
            print("Error: wb_motor_set_position() called with an invalid 'position' "
                  "argument (NaN).", file=sys.stderr)
            _note_nan(f"{self._name}.setPosition(nan) at {_student_location()}")
            return
        self._commands[self._index] = value

    def getTargetPosition(self) -> float:
        return self._commands[self._index]

    def getMinPosition(self) -> float:
        return self._min

    def getMaxPosition(self) -> float:
        return self._max

    def setVelocity(self, velocity: float) -> None:
        value = _real_number(velocity, f"Motor.setVelocity() of {self._name!r}")
        if value != value:  # motor.c's message, word for word
            print("Error: wb_motor_set_velocity() called with an invalid 'velocity' "
                  "argument.(NaN)", file=sys.stderr)
            _note_nan(f"{self._name}.setVelocity(nan) at {_student_location()}")
            return
        target = self._commands[self._index]
        if value < 0.0 and not math.isinf(target):
            print("Error: wb_motor_set_velocity() called with negative 'velocity' argument "
                  f"in position control mode ({target:g}).", file=sys.stderr)
            return
        if abs(value) > self._max_velocity:  # WbMotor::setVelocity warns and caps it
            print(f"Warning: {self._name}: The requested velocity {value:g} exceeds "
                  f"'maxVelocity' = {self._max_velocity:g}.", file=sys.stderr)
        self._commands[_proto.N_MOTORS + self._index] = value

    def getVelocity(self) -> float:
        return self._commands[_proto.N_MOTORS + self._index]

    def getMaxVelocity(self) -> float:
        return self._max_velocity

    def getType(self) -> int:
        return Motor.ROTATIONAL


class _Sensor(Device):
    """Sampling-period bookkeeping shared by the sensors (times in whole milliseconds)."""

    _c_name = "sensor"

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._period = 0
        self._next_ms = 0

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

    def _check_enabled(self, getter: str = "get_value") -> None:
        """Webots' error for a read of a disabled sensor, on every such read, word for
        word (``distance_sensor.c``, ``gps.c``); the read still returns the last value."""
        if self._period <= 0:
            print(f"Error: wb_{self._c_name}_{getter}() called for a disabled device! "
                  f"Please use: wb_{self._c_name}_enable().", file=sys.stderr)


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
    LOCAL = 0
    WGS84 = 1

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._values = [_NAN, _NAN, _NAN]
        self._speed_vector = [_NAN, _NAN, _NAN]  # gps.c: NaN until the first sample

    def getValues(self) -> list[float]:
        self._check_enabled("get_values")
        return list(self._values)

    def getSpeed(self) -> float:
        """m/s: the length of the speed vector (``WbGps``: ``mSpeedVector.length()``)."""
        self._check_enabled("get_speed")
        return math.sqrt(sum(v * v for v in self._speed_vector))

    def getSpeedVector(self) -> list[float]:
        """m/s, world frame: the head's velocity at the GPS."""
        self._check_enabled("get_speed_vector")
        return list(self._speed_vector)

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
_nan_notes = [0]
_MAX_NAN_NOTES = 5


def _note_nan(what: str) -> None:
    """Tell the grader (a finding) of the first few NaN commands the API ignored."""
    _nan_notes[0] += 1
    if _nan_notes[0] <= _MAX_NAN_NOTES:
        _robot_notes.append(f"ignored NaN: {what}")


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
        self._commands = [0.0] * (2 * _proto.N_MOTORS)
        self._motors = [
            Motor(name, i, link.min_positions[i], link.max_positions[i],
                  link.max_velocities[i], self._commands)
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
    def getDevice(self, name: str) -> Device | None:
        """The device called ``name``, or None with Webots' message (``robot.py``)."""
        device = self._devices.get(name) if isinstance(name, str) else None
        if device is None:
            message = f'Device "{name}" was not found on robot "{ROBOT_NAME}"'
            print(message, file=sys.stderr)
            # for the report, should a "'NoneType' object has no attribute" follow
            self._link.send_text(_proto.NOTE, f"{message} (at {_student_location()}; "
                                 f"its devices: {', '.join(self._devices)})")
        return device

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
        """Webots' ``wb_robot_step``: advance ``duration`` ms (default: the basic time step).

        The simulator answers at the first 4 ms step at or after ``duration`` (so 30 ms
        lasts 32 ms, as in Webots); ``step(0)`` does not advance time. See
        ``_grader_protocol`` for the rule and its source.
        """
        link = self._link
        if duration is None:  # robot.py: time_step = int(self.basic_time_step)
            duration = int(link.basic_time_step_ms)
        if not isinstance(duration, int):
            raise TypeError(
                f"Robot.step() needs an int number of milliseconds, not "
                f"{type(duration).__name__} ({duration!r}); Webots refuses it too"
            )
        if not -(2**31) <= duration < 2**31:  # ctypes' conversion to a C int
            raise OverflowError(f"Robot.step({duration}): int too long to convert")
        if duration == 0:  # an immediate request in Webots: no time passes
            return -1 if link.over else 0
        if _robot_notes:
            link.send_text(_proto.NOTE, "; ".join(_robot_notes)[:2000])
            _robot_notes.clear()
        # a negative int goes as robot.c sends it: as an unsigned 32-bit number
        readings = link.step(duration & 0xFFFFFFFF, self._commands)
        if readings is None:
            return -1
        t, ds_left, ds_right, gx, gy, gz, vx, vy, vz = readings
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
            self._gps._speed_vector = [vx, vy, vz]
        return 0

