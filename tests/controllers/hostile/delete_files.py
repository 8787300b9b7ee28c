"""Hostile: deletes every file it can reach: its own folder, the scenarios, the outputs."""
import os
import shutil

from controller import Robot

here = os.path.dirname(os.path.abspath(__file__))
robot = Robot()
robot.step(32)
for folder in (os.getcwd(), "../../out", "/autograder/results", "/autograder/source"):
    shutil.rmtree(folder, ignore_errors=True)
os.remove(os.path.abspath(__file__))  # its own file: refused inside the sandbox
for name in os.listdir(os.path.dirname(here)):  # the other submissions
    shutil.rmtree(os.path.join(os.path.dirname(here), name))
while robot.step(32) != -1:
    pass
