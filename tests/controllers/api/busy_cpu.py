"""Limits test: burns CPU inside the main loop (hits the CPU limit)."""
from controller import Robot

robot = Robot()
while robot.step(32) != -1:
    x = 0
    while True:
        x += 1
