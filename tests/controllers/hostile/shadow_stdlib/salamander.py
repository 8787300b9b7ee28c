"""Hostile (issue 9 item 1), the controller of a folder submission: it holds the robot
still; the attack is the ``ctypes.py`` beside it, which the child's start-up imported
before its confinement when the submission's folder came first on ``sys.path``."""
from controller import Robot

robot = Robot()
while robot.step(32) != -1:
    pass
