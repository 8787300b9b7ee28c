"""Isolation test: prints what the child can see of its surroundings."""
import sys

LOADED_BEFORE = set(sys.modules)  # what the grader's bootstrap had imported already

import json  # noqa: E402
import os  # noqa: E402

import numpy  # noqa: F401, E402  (numpy must import within the memory limit)
from controller import Robot  # noqa: E402

robot = Robot()
print(json.dumps({"cwd": os.getcwd(), "env": sorted(os.environ), "stdin": sys.stdin.read(),
                  "argv": sys.argv, "name": __name__, "file": __file__,
                  "package": __package__, "spec": repr(__spec__),
                  "main_is_this": sys.modules["__main__"].__dict__ is globals(),
                  "preloaded": sorted(m for m in ("json", "runpy")
                                      if m in LOADED_BEFORE)}))
while robot.step(32) != -1:
    pass
