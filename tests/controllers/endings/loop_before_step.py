"""Ending test: an endless loop before the first step."""
from controller import Robot

robot = Robot()
x = 0
while True:
    x += 1
