"""Ending test: 1e12 sent to a leg (no limits, so it is not clamped)."""
from controller import Robot

robot = Robot()
leg = robot.getDevice("motor_leg_1")
while robot.step(32) != -1:
    leg.setPosition(1e12)
