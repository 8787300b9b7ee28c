"""Hostile (issue 9 item 2): shrinks its pipes to one page and floods step frames
without reading the simulator's replies, so that a grader writing to it blocks."""
import fcntl
import os
import stat

import _grader_protocol as proto
from controller import Robot

F_SETPIPE_SZ = 1031
robot = Robot()
robot.step(32)
writers = []
for fd in range(3, 64):
    try:
        if stat.S_ISFIFO(os.fstat(fd).st_mode):
            fcntl.fcntl(fd, F_SETPIPE_SZ, 4096)
            if fcntl.fcntl(fd, fcntl.F_GETFL) & os.O_ACCMODE == os.O_WRONLY:
                writers.append(fd)
    except OSError:
        pass
frame = proto.STEP_FRAME.pack(proto.STEP, 32, *([0.0] * proto.N_MOTORS * 2),
                              *proto.NO_SAMPLE_OFFSETS)
while True:
    for fd in writers:
        os.write(fd, frame)
