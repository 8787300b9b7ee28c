"""Ending test: the script's loop stops after 2 s and the file ends."""
from controller import Robot

robot = Robot()
while robot.step(32) != -1 and robot.getTime() < 2.0:
    pass
