"""Ending test: os._exit(0) at start (no Python clean-up, no report)."""
import os

from controller import Robot

robot = Robot()
os._exit(0)
