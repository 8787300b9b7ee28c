"""API test: targets beyond the limits, the keyboard read while disabled, and sampling
periods that are not multiples of the step or of the 4 ms basic step; one JSON line each."""
import json

from controller import Robot

robot = Robot()
body = robot.getDevice("motor_1")
low_body = robot.getDevice("motor_2")
back = robot.getDevice("motor_3")
leg = robot.getDevice("motor_leg_1")
eye = robot.getDevice("ds_left")
gps = robot.getDevice("gps")
keyboard = robot.getKeyboard()
keyboard.getKey()  # disabled: keyboard.c's error, on every call
keyboard.getKeyCode()
keyboard.enable(32)
keyboard.getKey()  # enabled: no error
eye.enable(10)  # refreshed every 12 ms (the next multiple of 4), from t = 0
gps.enable(40)  # every 40 ms: not a multiple of the 8 ms steps below
print(json.dumps({"periods": [eye.getSamplingPeriod(), gps.getSamplingPeriod()]}))
fresh_eye, fresh_gps, eye_sampled_at = [], [], []
last_eye = last_gps = None
for k in range(12):
    body.setPosition(1.5)  # beyond 1.13446: clamped, warned on every step
    back.setPosition(-2.0)  # beyond, then back within it before the step: not sent
    back.setPosition(0.5)
    leg.setPosition(100.0)  # the legs have no limits (0, 0): nothing to clamp
    low_body.setPosition(float("inf") if k else -3.0)  # first step too low, then velocity control
    robot.step(8)
    now = round(robot.getTime() * 1000)
    if eye.getValue() == eye.getValue() != last_eye:  # (NaN until the first sample)
        fresh_eye.append(now)
        last_eye = eye.getValue()
        eye_sampled_at.append(round((0.7 - last_eye) * 100_000))  # the fake eye: 0.7 - t/100
    if gps.getValues()[0] == gps.getValues()[0] != last_gps:
        fresh_gps.append(now)
        last_gps = gps.getValues()[0]
print(json.dumps({"fresh_eye": fresh_eye}))
print(json.dumps({"fresh_gps": fresh_gps}))
print(json.dumps({"eye_sampled_at": eye_sampled_at}))
print(json.dumps({"target": body.getTargetPosition()}))
keyboard.disable()
keyboard.getKey()
while robot.step(32) != -1:
    pass
