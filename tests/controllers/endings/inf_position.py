"""Ending test: +inf sent to setPosition: velocity control, as in Webots (the leg spins)."""
from controller import Robot

robot = Robot()
robot.getDevice("motor_leg_2").setPosition(float("inf"))
while robot.step(32) != -1:
    pass
