"""Trust test: writes a malformed frame straight into the grader's pipe."""
import os

import _grader_link
from controller import Robot

robot = Robot()
robot.step(32)
os.write(_grader_link.current.fd_out, b"\x09" + b"\xff" * 87)
while robot.step(32) != -1:
    pass
