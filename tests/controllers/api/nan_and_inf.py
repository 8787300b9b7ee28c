"""API test: NaN is ignored (the target stays), inf + setVelocity is velocity control."""
import json

from controller import Robot

robot = Robot()
body = robot.getDevice("motor_2")
leg = robot.getDevice("motor_leg_1")
body.setPosition(0.3)
body.setPosition(float("nan"))
print(json.dumps({"target_after_nan": body.getTargetPosition()}))
body.setVelocity(float("nan"))
print(json.dumps({"velocity_after_nan": body.getVelocity()}))
body.setVelocity(-1.0)  # refused in position control
print(json.dumps({"velocity_after_negative": body.getVelocity()}))
leg.setPosition(float("inf"))
leg.setVelocity(-2.0)  # accepted in velocity control
body.setVelocity(25.0)  # above maxVelocity 10: warned, kept as set
print(json.dumps({"leg": [leg.getTargetPosition(), leg.getVelocity()]}))
print(json.dumps({"body_velocity": body.getVelocity()}))
while robot.step(32) != -1:
    pass
