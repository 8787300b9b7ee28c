"""Ending test: importing a module that does not exist."""
import salamander_helpers_that_do_not_exist  # noqa: F401
from controller import Robot

robot = Robot()
while robot.step(32) != -1:
    pass
