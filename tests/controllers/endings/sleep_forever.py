"""Ending test: time.sleep forever inside the main loop."""
import time

from controller import Robot

robot = Robot()
while robot.step(32) != -1:
    if robot.getTime() > 0.5:
        time.sleep(10_000)
