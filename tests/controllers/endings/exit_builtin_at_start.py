"""Ending test: the builtin exit(0), as a script may call it, before the first step."""
from controller import Robot

robot = Robot()
exit(0)
