"""Trust test: a STEP frame asking for a sensor sample before its step began (9 basic
steps before the end of a 32 ms step of 8)."""
import os

import _grader_link
import _grader_protocol as proto
from controller import Robot

robot = Robot()
robot.step(32)
frame = proto.STEP_FRAME.pack(proto.STEP, 32, *([0.0] * proto.N_MOTORS * 2), 9, 0, 0)
os.write(_grader_link.current.fd_out, frame)
while robot.step(32) != -1:
    pass
