"""Limits test: 0.2 s of wall-clock time per step (each within the per-step limit)."""
import time

from controller import Robot

robot = Robot()
while robot.step(32) != -1:
    time.sleep(0.2)
