"""API test: prints what the Webots-style calls return, one JSON line per observation."""
import json
import math

from controller import GPS, DistanceSensor, Keyboard, Motor, Robot


def show(name, value):
    if isinstance(value, float) and math.isnan(value):
        value = "nan"
    if isinstance(value, list):
        value = ["nan" if isinstance(v, float) and math.isnan(v) else v for v in value]
    print(json.dumps({name: value}))


robot = Robot()
left = robot.getDevice("ds_left")
right = robot.getDevice("ds_right")
gps = robot.getDevice("gps")
leg = robot.getDevice("motor_leg_1")
body = robot.getDevice("motor_1")
keyboard = robot.getKeyboard()
keyboard.enable(32)
show("types", [isinstance(left, DistanceSensor), isinstance(gps, GPS), isinstance(body, Motor),
               isinstance(keyboard, Keyboard)])
show("basic_time_step", robot.getBasicTimeStep())
show("time_before", robot.getTime())
show("left_before_enable", left.getValue())
left.enable(32)
right.enable(64)
show("left_enabled_before_step", left.getValue())
show("gps_before_enable", gps.getValues())
show("body_limits", [body.getMinPosition(), body.getMaxPosition()])
show("leg_limits", [leg.getMinPosition(), leg.getMaxPosition()])
body.setPosition(0.25)
show("target", body.getTargetPosition())
show("key", keyboard.getKey())
show("old_getter_same", robot.getMotor("motor_1") is body)
for _ in range(3):
    show("step", robot.step(32))
    show("time", robot.getTime())
    show("left", left.getValue())
    show("right", right.getValue())
    show("gps", gps.getValues())
gps.enable(32)
robot.step(64)
show("time_after_64", robot.getTime())
show("gps_after_enable", gps.getValues())
while robot.step(32) != -1:
    pass
show("after_end", [robot.step(32), robot.step(32)])
