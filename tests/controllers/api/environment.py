"""Isolation test: prints what the child can see of its surroundings."""
import json
import os
import sys

import numpy  # noqa: F401  (numpy must import within the memory limit)
from controller import Robot

robot = Robot()
print(json.dumps({"cwd": os.getcwd(), "env": sorted(os.environ), "stdin": sys.stdin.read(),
                  "argv": sys.argv, "name": __name__}))
while robot.step(32) != -1:
    pass
