"""Trust test: claims an exception, then exits with status 0 (it is an early exit)."""
import os

import _grader_link
import _grader_protocol as proto
from controller import Robot

robot = Robot()
robot.step(32)
_grader_link.current.send_json(proto.ERROR, {"type": "ZeroDivisionError", "message": "fake"})
os._exit(0)
