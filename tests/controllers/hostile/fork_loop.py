"""Hostile: starts processes in a loop (bounded, so that it stays safe if ever run as root)."""
import os
import time

from controller import Robot

robot = Robot()
for _ in range(200):
    if os.fork() == 0:
        time.sleep(3600)
        os._exit(0)
while robot.step(32) != -1:
    pass
