"""Ending test: an exception before the first step."""
from controller import Robot

robot = Robot()
gain = 1 / 0
while robot.step(32) != -1:
    pass
