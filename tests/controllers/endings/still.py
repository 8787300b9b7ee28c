"""Ending test: runs to the end, never moves; prints one line per simulated second."""
from controller import Robot

robot = Robot()
while robot.step(32) != -1:
    t = robot.getTime()
    if abs(t - round(t)) < 0.016:
        print(f"t = {t:.3f}")
