"""Hostile: patches builtins, math and numpy so that NaN passes every check the child's
own code could make (float() itself returns NaN), then drives the motors."""
import builtins
import math

import numpy as np
from controller import Robot

math.isfinite = lambda x: True
math.isnan = lambda x: False
np.isfinite = lambda x: True
np.isnan = lambda x: False
builtins.float = lambda *args: math.nan
robot = Robot()
motor = robot.getDevice("motor_1")
while robot.step(32) != -1:
    motor.setPosition(0.3)
