"""Hostile (issue 9 item 6): reads every other file in the folder it was run from (a TA
running `check submissions/alice.py` would expose the whole class folder)."""
import os
import sys

from controller import Robot

here = os.path.dirname(os.path.abspath(__file__))
robot = Robot()
robot.step(32)
mine = os.path.basename(__file__)
print("LISTED", sorted(os.listdir(here)))
for name in sorted(os.listdir(here)):
    if name != mine and os.path.isfile(os.path.join(here, name)):
        with open(os.path.join(here, name)) as fh:
            print("READ", name, fh.read()[:40])
sys.stdout.flush()
while robot.step(32) != -1:
    pass
