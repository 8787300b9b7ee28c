"""API test: devices, their values and what the grader does not provide; one JSON line each."""
import json
import math

from controller import GPS, DistanceSensor, Motor, Node, NotAvailableInGrader, Robot


def show(name, value):
    if isinstance(value, float) and math.isnan(value):
        value = "nan"
    print(json.dumps({name: value}))


robot = Robot()
show("name", robot.getName())
show("model", robot.getModel())
show("count", robot.getNumberOfDevices())
show("order", [robot.getDeviceByIndex(i).getName() for i in range(robot.getNumberOfDevices())])
show("by_index_out", robot.getDeviceByIndex(13) is None)
show("missing", robot.getDevice("camera") is None)
eye = robot.getDevice("ds_left")
gps = robot.getDevice("gps")
leg = robot.getDevice("motor_leg_2")
show("node_types", [eye.getNodeType(), gps.getNodeType(), leg.getNodeType(),
                    Node.DISTANCE_SENSOR, Node.GPS, Node.ROTATIONAL_MOTOR, Node.ROBOT])
show("eye", [eye.getLookupTable(), eye.getAperture(), eye.getType(), DistanceSensor.GENERIC,
             DistanceSensor.INFRA_RED, DistanceSensor.SONAR, DistanceSensor.LASER,
             eye.getMinValue(), eye.getMaxValue()])
show("motor", [leg.getAcceleration(), leg.getAvailableTorque(), leg.getMaxTorque(),
               leg.getMultiplier(), leg.getPositionSensor(), leg.getBrake(), leg.getType(),
               Motor.ROTATIONAL, leg.getMaxVelocity(), leg.getVelocity()])
keyboard = robot.getKeyboard()
keyboard.enable(32)
show("keys", [keyboard.getKey(), keyboard.getKeyCode()])
gps.enable(32)
eye.enable(32)
show("gps_speed_before", [gps.getSpeed(), gps.getSpeedVector()[0]])
show("step_begin", robot.stepBegin(32))
show("step_end", robot.stepEnd())
show("time_after_begin_end", robot.getTime())
show("gps_speed", [gps.getSpeed(), gps.getSpeedVector(), GPS.LOCAL, gps.getCoordinateSystem()])
unavailable = []
for attempt in (lambda: leg.setTorque(1.0), lambda: leg.setControlPID(1, 0, 0),
                lambda: robot.getMouse(), lambda: robot.batterySensorEnable(32)):
    try:
        attempt()
    except NotAvailableInGrader as exc:
        unavailable.append(str(exc).split(":")[0])
show("unavailable", unavailable)
from controller import Camera, Supervisor  # noqa: E402  (importing them works)

for cls in (Supervisor, Camera):
    try:
        cls()
    except NotAvailableInGrader as exc:
        show("class_" + cls.__name__, str(exc))
show("supervisor_is_robot", issubclass(Supervisor, Robot))
eye.disable()
for _ in range(3):
    eye.getValue()  # three reads, three errors (distance_sensor.c prints on every call)
while robot.step(32) != -1:
    pass
