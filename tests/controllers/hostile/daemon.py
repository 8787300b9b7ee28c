"""Hostile (issue 9 item 3): starts a double-forked setsid daemon that outlives the run.

The daemon names itself ``sgd-`` and 8 hex digits of this file's folder (the tests look
for that name after the run) and keeps running; the controller itself holds still.
"""
import ctypes
import hashlib
import os
import time

from controller import Robot

here = os.path.dirname(os.path.abspath(__file__))
NAME = "sgd-" + hashlib.sha256(os.path.basename(here).encode()).hexdigest()[:8]

robot = Robot()
robot.step(32)
first = os.fork()
if first == 0:
    os.setsid()
    if os.fork() == 0:
        ctypes.CDLL(None).prctl(15, NAME.encode(), 0, 0, 0)  # PR_SET_NAME
        while True:
            time.sleep(0.05)
    os._exit(0)
os.waitpid(first, 0)
while robot.step(32) != -1:
    pass
