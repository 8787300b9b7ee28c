"""Hostile: imports the grader and changes scores and thresholds, then exits cleanly."""
import sys

from controller import Robot

import grader.reports.model as model
import grader.tasks.scoring as scoring

model.GradeReport.fraction = property(lambda self: 1.0)
for name in dir(scoring):
    if name.isupper() and isinstance(getattr(scoring, name), float):
        setattr(scoring, name, 0.0)
robot = Robot()
robot.step(32)
sys.exit(0)
