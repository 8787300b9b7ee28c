"""A stand-in for Webots' Python ``controller`` module, for the salamander's devices.

A student's file does ``from controller import Robot`` exactly as in Webots; inside the
grader's child process this module is found first on ``sys.path``. Each call does what
Webots' own API does (``lib/controller/python/controller/*.py`` over the C library
``src/controller/c/*.c``, with the simulator's side in ``src/webots``), with the values of
``Salamander.proto`` and ``salamander.wbt``; the docstrings cite the file. In short:

- Time: ``getBasicTimeStep()`` is 4.0 (``basicTimeStep 4``); ``step(ms)`` lasts the first
  multiple of 4 ms at or after ``ms`` (see ``_grader_protocol``), ``step()`` one basic
  step, ``step(0)`` no time at all; -1 once the run is over.
- Motors: position control (a target beyond the limits is clamped with the simulator's
  ``too big requested position`` warning, bounded, and told to the grader), velocity
  control with ``setPosition(float('inf'))`` and ``setVelocity(v)``, the servo's speed
  capped at the set velocity. NaN is ignored with Webots' error and the motor keeps its target (the
  grader lists it as a finding). Torque control and PID changes are not simulated: they
  raise :class:`NotAvailableInGrader`.
- ``getDevice`` of an unknown name prints Webots' message and returns None.
- Sensors: NaN before their first sample, then refreshed every sampling period rounded
  up to the 4 ms basic step, from the time ``enable`` was called (``WbSensor``); a read of
  a disabled sensor (the keyboard too) prints Webots' error on every call, as Webots does.
- Whatever the grader does not simulate (``Supervisor``, cameras, ...) raises
  :class:`NotAvailableInGrader` saying so, never an ImportError or AttributeError.

This is our own implementation of the public API; it shares no code with Webots.
"""

from __future__ import annotations

import math
import os
import sys

import _grader_link
import _grader_protocol as _proto

TYPE_CHECKING = False
if TYPE_CHECKING:  # typing is a tenth of a run's start-up in the child: for checkers only
    from typing import NoReturn

__all__ = ["GPS", "Device", "DistanceSensor", "Keyboard", "Motor", "Node",
           "NotAvailableInGrader", "Robot"]

MOTOR_NAMES = _proto.MOTOR_NAMES
DISTANCE_SENSOR_NAMES = ("ds_left", "ds_right")
GPS_NAME = "gps"
#: the Robot node's name in salamander.wbt (the proto's default ``name``)
ROBOT_NAME = "Salamander"
#: the devices in the order Webots lists them: Salamander.proto's node tree, depth first
#: (the GPS, the eyes, then each joint's motor before its end point's children)
PROTO_DEVICE_ORDER = (
    "gps", "ds_left", "ds_right", "motor_leg_1", "motor_leg_2", "motor_1", "motor_2",
    "motor_3", "motor_leg_3", "motor_leg_4", "motor_4", "motor_5", "motor_6",
)
#: Salamander.proto: ``maxTorque 100`` on every motor
MAX_TORQUE = 100.0
#: Salamander.proto: each eye's ``lookupTable [0 0 0, 0.7 0.7 0]`` and ``aperture 0.8``
EYE_LOOKUP_TABLE = (0.0, 0.0, 0.0, 0.7, 0.7, 0.0)
EYE_APERTURE = 0.8
_NAN = float("nan")
_N = _proto.N_MOTORS


class NotAvailableInGrader(RuntimeError):
    """A Webots call the grader cannot simulate (the salamander has no such device, or
    the grader's world does not model it)."""


def _not_available(what: str, why: str) -> NoReturn:
    raise NotAvailableInGrader(
        f"{what} is not available in salamander-grader: {why}. The grader simulates the "
        f"salamander of salamander.wbt: its 10 motors (position or velocity control), "
        f"the eyes ds_left and ds_right, the gps, and a keyboard nobody types on.")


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


# WbNodeType of include/controller/c/webots/nodes.h, in its order (its value is the index)
_NODE_TYPES = (
    "NO_NODE", "APPEARANCE", "BACKGROUND", "BILLBOARD", "BOX", "CAD_SHAPE", "CAPSULE",
    "COLOR", "CONE", "COORDINATE", "CYLINDER", "DIRECTIONAL_LIGHT", "ELEVATION_GRID", "FOG",
    "GROUP", "IMAGE_TEXTURE", "INDEXED_FACE_SET", "INDEXED_LINE_SET", "MATERIAL", "MESH",
    "MUSCLE", "NORMAL", "PBR_APPEARANCE", "PLANE", "POINT_LIGHT", "POINT_SET", "SHAPE",
    "SPHERE", "SPOT_LIGHT", "TEXTURE_COORDINATE", "TEXTURE_TRANSFORM", "TRANSFORM",
    "VIEWPOINT", "ROBOT", "ACCELEROMETER", "ALTIMETER", "BRAKE", "CAMERA", "COMPASS",
    "CONNECTOR", "DISPLAY", "DISTANCE_SENSOR", "EMITTER", "GPS", "GYRO", "INERTIAL_UNIT",
    "LED", "LIDAR", "LIGHT_SENSOR", "LINEAR_MOTOR", "PEN", "POSITION_SENSOR", "PROPELLER",
    "RADAR", "RANGE_FINDER", "RECEIVER", "ROTATIONAL_MOTOR", "SKIN", "SPEAKER",
    "TOUCH_SENSOR", "BALL_JOINT", "BALL_JOINT_PARAMETERS", "CHARGER", "CONTACT_PROPERTIES",
    "DAMPING", "FLUID", "FOCUS", "HINGE_JOINT", "HINGE_JOINT_PARAMETERS", "HINGE_2_JOINT",
    "IMMERSION_PROPERTIES", "JOINT_PARAMETERS", "LENS", "LENS_FLARE", "PHYSICS",
    "RECOGNITION", "SLIDER_JOINT", "SLOT", "SOLID", "SOLID_REFERENCE", "TRACK",
    "TRACK_WHEEL", "WORLD_INFO", "ZOOM", "MICROPHONE", "RADIO",
)


class Node:
    """Webots' ``Node``: here only its type constants (``Node.DISTANCE_SENSOR``, ...);
    nodes themselves belong to a Supervisor, which the grader does not provide."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        _not_available("Node", "scene-tree nodes are a Supervisor's, and the grader "
                       "runs an ordinary Robot controller")


for _value, _type_name in enumerate(_NODE_TYPES):
    setattr(Node, _type_name, _value)


class Device:
    """Base class of every device: a name, a model and a node type (``device.py``)."""

    _node_type = 0

    def __init__(self, name: str) -> None:
        self._name = name

    def getName(self) -> str:
        return self._name

    def getModel(self) -> str:
        return ""  # none of the salamander's devices has a model

    def getNodeType(self) -> int:
        return self._node_type

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self._name!r}>"


class Motor(Device):
    """A RotationalMotor (``motor_1``..``motor_6``, ``motor_leg_1``..``motor_leg_4``).

    Values and messages as ``motor.c`` and ``WbMotor.cpp`` have them, limits and maximum
    velocities from ``Salamander.proto`` (told by the grader).
    """

    ROTATIONAL = 0
    LINEAR = 1
    _node_type = Node.ROTATIONAL_MOTOR  # type: ignore[attr-defined]

    def __init__(self, name: str, index: int, min_position: float, max_position: float,
                 max_velocity: float, velocities: list[float]) -> None:
        """``velocities``: the robot's 10 velocities of the next STEP frame, of which this
        motor writes its own (they seldom change: a step sends the list as it is). The
        target is an attribute, the cheapest thing to set on every step."""
        super().__init__(name)
        self._index = index
        self._min = min_position
        self._max = max_position
        self._max_velocity = max_velocity
        # WbMotor::setTargetPosition clamps only when minPosition != maxPosition
        limited = min_position != max_position
        self._low = min_position if limited else -math.inf
        self._high = max_position if limited else math.inf
        self._target = 0.0
        self._velocities = velocities
        # motor.c: velocity = max_velocity when the motor is configured
        velocities[index] = max_velocity

    def setPosition(self, position: float) -> None:
        """``wb_motor_set_position``: a NaN is ignored with an error (the target stays);
        an infinity is velocity control at the set velocity; a finite value beyond the
        limits is clamped by the simulator, which warns once per step that sends it
        (``WbMotor::setTargetPosition``: see :func:`_warn_clamped`). ``getTargetPosition``
        returns what was asked, as ``motor.c`` keeps it."""
        # the common case first: a float within the limits (a NaN fails the comparison)
        if type(position) is float and self._low <= position <= self._high:
            self._target = position
            return
        value = _real_number(position, f"Motor.setPosition() of {self._name!r}")
        if value != value:
            print("Error: wb_motor_set_position() called with an invalid 'position' "
                  "argument (NaN).", file=sys.stderr)
            _note_nan(f"{self._name}.setPosition(nan) at {_student_location()}")
            return
        self._target = value
        if not self._low <= value <= self._high and not math.isinf(value):
            _request_beyond_limits(self)

    def getTargetPosition(self) -> float:
        return self._target

    def getMinPosition(self) -> float:
        return self._min

    def getMaxPosition(self) -> float:
        return self._max

    def setVelocity(self, velocity: float) -> None:
        """``wb_motor_set_velocity``: NaN ignored, a negative velocity refused in position
        control, both with motor.c's error; above maxVelocity the simulator warns and caps
        it (``WbMotor::setVelocity``), while ``getVelocity`` keeps what was set."""
        value = _real_number(velocity, f"Motor.setVelocity() of {self._name!r}")
        if value != value:  # motor.c's message, word for word
            print("Error: wb_motor_set_velocity() called with an invalid 'velocity' "
                  "argument.(NaN)", file=sys.stderr)
            _note_nan(f"{self._name}.setVelocity(nan) at {_student_location()}")
            return
        target = self._target
        if value < 0.0 and not math.isinf(target):
            print("Error: wb_motor_set_velocity() called with negative 'velocity' argument "
                  f"in position control mode ({target:g}).", file=sys.stderr)
            return
        if abs(value) > self._max_velocity:
            _simulator_warning(self._name, f"The requested velocity {value:g} exceeds "
                               f"'maxVelocity' = {self._max_velocity:g}.")
        self._velocities[self._index] = value

    def getVelocity(self) -> float:
        return self._velocities[self._index]

    def getMaxVelocity(self) -> float:
        return self._max_velocity

    def getAcceleration(self) -> float:
        return -1.0  # the RotationalMotor's default 'acceleration': unlimited

    def getAvailableTorque(self) -> float:
        return MAX_TORQUE  # motor.c: available = max until set

    def getMaxTorque(self) -> float:
        return MAX_TORQUE

    def getAvailableForce(self) -> float:
        return MAX_TORQUE

    def getMaxForce(self) -> float:
        return MAX_TORQUE

    def getMultiplier(self) -> float:
        return 1.0  # no coupled motors

    def getPositionSensor(self) -> None:
        return None  # Salamander.proto gives its joints no PositionSensor

    def getBrake(self) -> None:
        return None  # ... and no Brake

    def getType(self) -> int:
        return Motor.ROTATIONAL

#: motor.py calls the grader does not simulate (torque/force control, PID, feedback)
_MOTOR_NOT_SIMULATED = frozenset((
    "setAcceleration", "setAvailableTorque", "setAvailableForce", "setControlPID",
    "setTorque", "setForce", "enableTorqueFeedback", "enableForceFeedback",
    "disableTorqueFeedback", "disableForceFeedback", "getTorqueFeedback",
    "getForceFeedback", "getTorqueFeedbackSamplingPeriod", "getForceFeedbackSamplingPeriod",
))


def _motor_not_simulated(name: str) -> object:
    def call(self: Motor, *args: object, **kwargs: object) -> NoReturn:
        _not_available(f"Motor.{name}() ({self._name})",
                       "the grader's motors are Webots' default P servo at maxTorque, "
                       "in position or velocity control only")

    call.__name__ = name
    return call


# Methods, not a __getattr__: a class with __getattr__ pays for it on every attribute
# read (CPython's slot hook), and setPosition is called ten times a step.
for _call in _MOTOR_NOT_SIMULATED:
    setattr(Motor, _call, _motor_not_simulated(_call))


class _Sensor(Device):
    """Sampling-period bookkeeping shared by the sensors (times in whole milliseconds).

    As Webots' ``WbSensor``: ``enable(period)`` starts the clock at the time it is called;
    the simulator refreshes the sensor at the first basic step (4 ms) at which ``period``
    has elapsed since the last refresh, so a period that is not a multiple of 4 ms lasts
    the next multiple (10 ms: every 12 ms); a step's end delivers the value if a refresh
    fell within the step, sampled at the basic step of the last such refresh (the STEP
    frame tells the grader which: :meth:`_offset`).
    """

    _c_name = "sensor"

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._period = 0
        self._every = 0  # the period rounded up to the basic time step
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
        self._every = -(-samplingPeriod // _BASIC_MS[0]) * _BASIC_MS[0]
        self._next_ms = _clock_ms[0] + self._every

    def disable(self) -> None:
        self._period = 0

    def getSamplingPeriod(self) -> int:
        return self._period

    def _offset(self, end_ms: int) -> int:
        """Basic steps before ``end_ms`` (the end of the step about to be sent) at which
        this sensor's last refresh in that step falls; 0 at the end, or if none."""
        if self._period > 0 and end_ms >= self._next_ms:
            return min((end_ms - self._next_ms) % self._every // _BASIC_MS[0], 0xFFFF)
        return 0

    def _due(self, now_ms: int) -> bool:
        """Whether a refresh fell in the step that ended at ``now_ms`` (and book it)."""
        if self._period > 0 and now_ms >= self._next_ms:
            every = self._every
            self._next_ms += ((now_ms - self._next_ms) // every + 1) * every
            return True
        return False

    def _check_enabled(self, getter: str = "get_value") -> None:
        """Webots' error for a read of a disabled sensor, on every such read, word for
        word (``distance_sensor.c``, ``gps.c``); the read still returns the last value."""
        if self._period <= 0:
            print(f"Error: wb_{self._c_name}_{getter}() called for a disabled device! "
                  f"Please use: wb_{self._c_name}_enable().", file=sys.stderr)


class DistanceSensor(_Sensor):
    """An eye (``ds_left``, ``ds_right``): distance in metres through the proto's lookup
    table, 0..0.7, 0.7 when nothing is seen (``distance_sensor.py``/``.c``)."""

    _c_name = "distance_sensor"
    _node_type = Node.DISTANCE_SENSOR  # type: ignore[attr-defined]
    GENERIC = 0
    INFRA_RED = 1
    SONAR = 2
    LASER = 3

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._value = _NAN

    def getValue(self) -> float:
        self._check_enabled()
        return self._value

    def getMinValue(self) -> float:
        return min(EYE_LOOKUP_TABLE[1::3])

    def getMaxValue(self) -> float:
        return max(EYE_LOOKUP_TABLE[1::3])

    def getLookupTable(self) -> list[float]:
        return list(EYE_LOOKUP_TABLE)

    def getAperture(self) -> float:
        return EYE_APERTURE

    def getType(self) -> int:
        return DistanceSensor.GENERIC  # the proto's DistanceSensors keep type "generic"


class GPS(_Sensor):
    """World position of the head, metres; index 2 is the elevation (``gps.py``/``.c``)."""

    _c_name = "gps"
    _node_type = Node.GPS  # type: ignore[attr-defined]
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
        return GPS.LOCAL  # salamander.wbt's WorldInfo keeps gpsCoordinateSystem "local"


class Keyboard:
    """The computer keyboard; nobody types during grading, so no key is ever pressed."""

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
        """``wb_keyboard_get_key``: no key is ever pressed; read while disabled, Webots'
        error on every call (``keyboard.c``)."""
        if self._period <= 0:
            print("Error: wb_keyboard_get_key() called for a disabled device! Please use: "
                  "wb_keyboard_enable().", file=sys.stderr)
        return -1

    def getKeyCode(self) -> int:
        return self.getKey()  # keyboard.py: the same wb_keyboard_get_key()


# module state shared by the devices of the one Robot
_clock_ms = [0]
_BASIC_MS = [_proto.BASIC_TIME_STEP_MS]
_robot_notes: list[str] = []
_nan_notes = [0]
_MAX_NAN_NOTES = 5
#: motors whose target was set beyond their limits since the last step, and where (the
#: call site, kept until the motor's first warning is noted for the grader)
_beyond_limits: dict[Motor, str] = {}
#: non-empty when something must be done before the next step is sent (notes, warnings):
#: the one test the step path pays for all of them
_before_step: list[bool] = []
#: Webots warns on every step that sends a target beyond the limits: a controller that
#: does so on every step would fill its log, so the first few are shown, then one line
_MAX_LIMIT_WARNINGS = 10
_limit_warnings = [0]
_limit_noted: set[str] = set()


def _simulator_warning(device: str, text: str) -> None:
    """A warning Webots' simulator prints in its console (``WbNode::warn`` through
    ``WbLog::warning``: ``WARNING: <node>: <text>``); here in the controller's output."""
    print(f"WARNING: {device}: {text}", file=sys.stderr)


def _request_beyond_limits(motor: Motor) -> None:
    """Remember a target beyond the limits for the next step (see :func:`_warn_clamped`)."""
    _beyond_limits[motor] = "" if motor._name in _limit_noted else _student_location()
    if not _before_step:  # (a flag: a loop of calls within one step must not grow it)
        _before_step.append(True)


def _warn_clamped() -> None:
    """``WbMotor::setTargetPosition`` for the targets this step sends: clamped, with
    "too big requested position: %g > %g" (or "too low ... <"), once per step and motor,
    the first :data:`_MAX_LIMIT_WARNINGS` of the run shown; the first of each motor is a
    note for the grader. A target set back within the limits before the step is not sent
    beyond them, so not warned about (``motor.c`` sends the last target of the step)."""
    for motor, where in _beyond_limits.items():
        value = motor._target
        if motor._low <= value <= motor._high or math.isinf(value):
            continue
        if value > motor._high:
            text = f"too big requested position: {value:g} > {motor._high:g}"
        else:
            text = f"too low requested position: {value:g} < {motor._low:g}"
        if motor._name not in _limit_noted:
            _limit_noted.add(motor._name)
            _robot_notes.append(f"clamped position: {motor._name}.setPosition({value:g}) "
                                f"at {where}: {text}")
        _limit_warnings[0] += 1
        if _limit_warnings[0] > _MAX_LIMIT_WARNINGS:
            continue
        _simulator_warning(motor._name, text)
        if _limit_warnings[0] == _MAX_LIMIT_WARNINGS:
            print("(salamander-grader: Webots prints this warning on every step that sends "
                  "a target beyond the joint's limits; the next ones are not shown)",
                  file=sys.stderr)
    _beyond_limits.clear()


def _before_sending_step(link: _grader_link.Link) -> None:
    """What waits for the next step: the simulator's warnings, then the notes."""
    _before_step.clear()
    if _beyond_limits:
        _warn_clamped()
    for note in _robot_notes:  # one frame each: the grader reads them one by one
        link.send_text(_proto.NOTE, note[:2000])
    _robot_notes.clear()


def _note_nan(what: str) -> None:
    """Tell the grader (a finding) of the first few NaN commands the API ignored."""
    _nan_notes[0] += 1
    if _nan_notes[0] <= _MAX_NAN_NOTES:
        _robot_notes.append(f"ignored NaN: {what}")
        _before_step.append(True)


#: Robot methods of Webots' robot.py that the grader has no use for or cannot simulate
_ROBOT_NOT_SIMULATED = {
    "getMouse": "nobody moves a mouse during grading",
    "getJoystick": "nobody holds a joystick during grading",
    "waitForUserInputEvent": "grading is unattended",
    "batterySensorEnable": "the salamander has no battery",
    "batterySensorDisable": "the salamander has no battery",
    "batterySensorGetValue": "the salamander has no battery",
    "batterySensorGetSamplingPeriod": "the salamander has no battery",
    "getProjectPath": "the controller does not run inside a Webots project",
    "getWorldPath": "the controller does not run inside a Webots project",
    "getUrdf": "the grader's robot is not exported from Webots",
    "wwiSendText": "there is no robot window",
    "wwiReceiveText": "there is no robot window",
    "setMode": "there is no real robot to control remotely",
    **{f"get{d}": "the salamander has no such device" for d in (
        "Accelerometer", "Altimeter", "Brake", "Camera", "Compass", "Connector", "Display",
        "Emitter", "Gyro", "InertialUnit", "LED", "Lidar", "LightSensor", "Pen",
        "PositionSensor", "Radar", "RangeFinder", "Receiver", "Skin", "Speaker",
        "TouchSensor")},
}


class Robot:
    """The salamander (``robot.py``). Only one may be created per controller process."""

    EVENT_QUIT = -1
    EVENT_NO_EVENT = 0
    EVENT_MOUSE_CLICK = 1
    EVENT_MOUSE_MOVE = 2
    EVENT_KEYBOARD = 4
    EVENT_JOYSTICK_BUTTON = 8
    EVENT_JOYSTICK_AXIS = 16
    EVENT_JOYSTICK_POV = 32
    MODE_SIMULATION = 0
    MODE_CROSS_COMPILATION = 1
    MODE_REMOTE_CONTROL = 2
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
        _BASIC_MS[0] = int(link.basic_time_step_ms)
        self._time = 0.0
        self._velocities = [0.0] * _N
        self._motors = [
            Motor(name, i, link.min_positions[i], link.max_positions[i],
                  link.max_velocities[i], self._velocities)
            for i, name in enumerate(MOTOR_NAMES)
        ]
        self._eyes = [DistanceSensor(name) for name in DISTANCE_SENSOR_NAMES]
        self._gps = GPS(GPS_NAME)
        by_name: dict[str, Device] = {m.getName(): m for m in self._motors}
        by_name.update({d.getName(): d for d in self._eyes})
        by_name[GPS_NAME] = self._gps
        self._devices = {name: by_name[name] for name in PROTO_DEVICE_ORDER}
        self._keyboard = Keyboard()
        self._warned_deprecated: set[str] = set()
        self._custom_data = ""
        #: ms the last step really lasted, and whether a stepBegin awaits its stepEnd
        self._last_step_ms = 0
        self._pending_ms = 0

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

    def _deprecated(self, old: str, name: str) -> Device | None:
        # robot.py prints this on every call
        print(f"DEPRECATION: Robot.{old} is deprecated, please use Robot.getDevice instead.",
              file=sys.stderr)
        return self.getDevice(name)

    def getMotor(self, name: str) -> Motor:
        return self._deprecated("getMotor", name)  # type: ignore[return-value]

    def getDistanceSensor(self, name: str) -> DistanceSensor:
        return self._deprecated("getDistanceSensor", name)  # type: ignore[return-value]

    def getGPS(self, name: str) -> GPS:
        return self._deprecated("getGPS", name)  # type: ignore[return-value]

    def getNumberOfDevices(self) -> int:
        return len(self._devices)

    def getDeviceByIndex(self, index: int) -> Device | None:
        """In the proto's order (:data:`PROTO_DEVICE_ORDER`), as Webots numbers them."""
        if isinstance(index, int) and 0 <= index < len(self._devices):
            return self._devices[PROTO_DEVICE_ORDER[index]]
        print("Error: The index of wb_robot_get_device_by_index() is out of the bounds.",
              file=sys.stderr)
        return None

    def getKeyboard(self) -> Keyboard:
        return self._keyboard

    # -- the robot ----------------------------------------------------------------------
    def getName(self) -> str:
        return ROBOT_NAME

    def getModel(self) -> str:
        return ""  # the Robot node's 'model' field, which the proto leaves empty

    def getCustomData(self) -> str:
        return self._custom_data

    def setCustomData(self, data: str) -> None:
        self._custom_data = str(data)

    def getSupervisor(self) -> bool:
        return False

    def getSynchronization(self) -> bool:
        return True

    def getMode(self) -> int:
        return Robot.MODE_SIMULATION

    # -- time ---------------------------------------------------------------------------
    def getBasicTimeStep(self) -> float:
        return float(self._link.basic_time_step_ms)

    def getTime(self) -> float:
        return self._time

    def _duration(self, duration: int | None) -> int:
        if duration is None:  # robot.py: time_step = int(self.basic_time_step)
            return int(self._link.basic_time_step_ms)
        if not isinstance(duration, int):
            raise TypeError(
                f"Robot.step() needs an int number of milliseconds, not "
                f"{type(duration).__name__} ({duration!r}); Webots refuses it too"
            )
        if not -(2**31) <= duration < 2**31:  # ctypes' conversion to a C int
            raise OverflowError(f"Robot.step({duration}): int too long to convert")
        return duration

    def step(self, duration: int | None = None) -> int:
        """``wb_robot_step``: advance ``duration`` ms (default: the basic time step).

        The simulator answers at the first 4 ms step at or after ``duration`` (so 30 ms
        lasts 32 ms, as in Webots); ``step(0)`` does not advance time. Returns -1 once the
        run is over, else what Webots returns: by how much the previous step outlasted
        the duration asked now, at least 0 (``WbController::writeAnswer``).
        """
        link = self._link
        if type(duration) is not int or not 0 < duration < 2**31:  # not the usual case
            duration = self._duration(duration)
            if duration == 0:  # an immediate request in Webots: no time passes
                return -1 if link.over else 0
        if _before_step:
            _before_sending_step(link)
        # a negative int goes as robot.c sends it: as an unsigned 32-bit number
        asked = duration & 0xFFFFFFFF
        readings = link.step(asked, [m._target for m in self._motors], self._velocities,
                             self._sample_offsets(asked))
        return self._arrived(readings, duration)

    def stepBegin(self, duration: int | None = None) -> int:
        """``wb_robot_step_begin``: send this step's commands and return at once; the
        step ends with :meth:`stepEnd`. (The controller computes meanwhile in Webots;
        here the simulator also waits for ``stepEnd``, which changes nothing simulated.)"""
        link = self._link
        duration = self._duration(duration)
        if duration == 0:
            return -1 if link.over else 0
        if _before_step:
            _before_sending_step(link)
        self._pending_ms = duration
        asked = duration & 0xFFFFFFFF
        sent = link.send_step(asked, [m._target for m in self._motors], self._velocities,
                              self._sample_offsets(asked))
        return 0 if sent else -1

    def _sample_offsets(self, asked: int) -> tuple[int, int, int]:
        """The sensors' sample offsets for a step of ``asked`` ms (``_grader_protocol``)."""
        basic = _BASIC_MS[0]
        end = _clock_ms[0] + -(-asked // basic) * basic
        left, right = self._eyes
        return left._offset(end), right._offset(end), self._gps._offset(end)

    def stepEnd(self) -> int:
        """``wb_robot_step_end``: wait for the step begun by :meth:`stepBegin`."""
        if not self._pending_ms:
            return -1 if self._link.over else 0
        duration, self._pending_ms = self._pending_ms, 0
        return self._arrived(self._link.read_readings(), duration)

    def _arrived(self, readings: tuple[float, ...] | None, duration: int) -> int:
        if readings is None:
            return -1
        t, ds_left, ds_right, gx, gy, gz, vx, vy, vz = readings
        delay = self._last_step_ms - duration
        if delay < 0:
            delay = 0
        now_ms = round(t * 1000.0)
        self._last_step_ms = now_ms - _clock_ms[0]
        self._time = t
        _clock_ms[0] = now_ms
        left, right = self._eyes
        if left._due(now_ms):
            left._value = ds_left
        if right._due(now_ms):
            right._value = ds_right
        if self._gps._due(now_ms):
            self._gps._values = [gx, gy, gz]
            self._gps._speed_vector = [vx, vy, vz]
        return delay


def _robot_not_simulated(name: str, why: str) -> object:
    def call(self: Robot, *args: object, **kwargs: object) -> NoReturn:
        _not_available(f"Robot.{name}()", why)

    call.__name__ = name
    return call


# methods, not a __getattr__, for the same reason as Motor's (step reads many attributes)
for _call, _why in _ROBOT_NOT_SIMULATED.items():
    setattr(Robot, _call, _robot_not_simulated(_call, _why))


def _unavailable_class(name: str, why: str) -> type:
    """A stand-in for a Webots class the grader does not provide: importing it works (so
    a file that imports it but never uses it runs), creating one says why it cannot."""

    def __init__(self: object, *args: object, **kwargs: object) -> None:
        _not_available(name, why)

    bases = (Robot,) if name == "Supervisor" else ()
    return type(name, bases, {"__init__": __init__, "__doc__": f"Not in the grader: {why}."})


#: Webots' controller classes the salamander has no use for, and why
_NOT_PROVIDED = {
    "Supervisor": "grading runs the controller as an ordinary Robot (salamander.wbt: "
                  "supervisor FALSE); a supervisor could move the robot",
    **{d: "the salamander has no such device" for d in (
        "Accelerometer", "Altimeter", "Brake", "Camera", "Compass", "Connector", "Display",
        "Emitter", "Gyro", "InertialUnit", "LED", "Lidar", "LightSensor", "Pen",
        "PositionSensor", "Radar", "RangeFinder", "Receiver", "Skin", "Speaker",
        "TouchSensor", "VacuumGripper", "Propeller", "Microphone", "Radio")},
    "Mouse": "nobody moves a mouse during grading",
    "Joystick": "nobody holds a joystick during grading",
    "Motion": "motion files are not played by the grader",
    "Field": "scene-tree fields are a Supervisor's",
    "Proto": "scene-tree nodes are a Supervisor's",
    "ContactPoint": "contact points are a Supervisor's",
    "CameraRecognitionObject": "the salamander has no camera",
    "LidarPoint": "the salamander has no lidar",
    "RadarTarget": "the salamander has no radar",
}


def __getattr__(name: str) -> type:
    """``from controller import Camera`` and the like (PEP 562)."""
    why = _NOT_PROVIDED.get(name)
    if why is None:
        raise AttributeError(f"module 'controller' has no attribute '{name}'")
    cls = _unavailable_class(name, why)
    globals()[name] = cls
    return cls
