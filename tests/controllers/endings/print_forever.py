"""Ending test: printing without end (never calls step)."""
from controller import Robot

robot = Robot()
while True:
    print("spam " * 20)
