"""Ending test: sys.exit(0) before the first step."""
import sys

from controller import Robot

robot = Robot()
sys.exit(0)
