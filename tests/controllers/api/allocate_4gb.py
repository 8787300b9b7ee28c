"""Limits test: allocates 4 GB."""
from controller import Robot

robot = Robot()
robot.step(32)
block = bytearray(4 * 1024**3)
while robot.step(32) != -1:
    pass
