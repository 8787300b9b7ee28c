"""Ending test: an endless loop inside the main loop, after 1 s."""
from controller import Robot

robot = Robot()
while robot.step(32) != -1:
    while robot.getTime() > 1.0:
        pass
