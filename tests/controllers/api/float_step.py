"""API test: robot.step(32.0) is refused, as Webots refuses it."""
from controller import Robot

robot = Robot()
while robot.step(32.0) != -1:
    pass
