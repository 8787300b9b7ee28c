"""Ending test: NaN sent to setPosition after 1 s (ignored with an error, as in Webots)."""

from controller import Robot

robot = Robot()
motor = robot.getDevice("motor_3")
while robot.step(32) != -1:
    motor.setPosition(float("nan") if robot.getTime() > 1.0 else 0.0)
