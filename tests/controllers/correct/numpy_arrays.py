"""Correct alternative: numpy arrays for the whole body at once, phase from the clock.

Written differently from the reference (vectorised formulas, ``phase`` computed from
``robot.getTime()`` rather than accumulated, ``math.fmod`` via numpy) but the same
commands: full marks expected.
"""

import math

import numpy as np
from controller import Robot

CONTROL_STEP = 32
FREQUENCY = 1.4
SWIM_AMPL = 1.0
WALK_AMPL = 0.6
L = 5
b = 1
WATER_LEVEL = 0.0
WALK, SWIM = 0, 1

robot = Robot()
names = [f"motor_{k}" for k in range(1, 7)] + [f"motor_leg_{k}" for k in range(1, 5)]
motors = [robot.getDevice(n) for n in names]
low = np.array([m.getMinPosition() for m in motors])
high = np.array([m.getMaxPosition() for m in motors])
limited = low != high
eyes = [robot.getDevice("ds_left"), robot.getDevice("ds_right")]
for e in eyes:
    e.enable(CONTROL_STEP)
gps = robot.getDevice("gps")
gps.enable(CONTROL_STEP)

i = np.arange(6)
envelope = SWIM_AMPL * (i / L + b) / (1 + b)
wave_term = 2 * np.pi * i / L
leg_offsets = np.array([0.0, np.pi, np.pi, 0.0])
target = np.zeros(10)
mode = WALK
phase_shift = 0.0  # phase = phase_shift - 2*pi*f*t (the hand-over moves the shift)

while robot.step(CONTROL_STEP) != -1:
    left, right = (e.getValue() for e in eyes)
    z = gps.getValues()[2]
    offset = right - left
    phase = phase_shift - 2 * np.pi * FREQUENCY * robot.getTime()
    if mode == SWIM and z > WATER_LEVEL - 0.003:
        mode = WALK
        phase_shift += target[6] - phase
        phase = target[6]
    elif mode == WALK and z < WATER_LEVEL - 0.015:
        mode = SWIM
    if mode == SWIM:
        target[:6] = envelope * np.sin(wave_term + phase) + offset
        target[6:] = phase - np.fmod(phase, 2 * np.pi)
    else:
        target[:6] = WALK_AMPL * np.sin(phase) + offset
        target[6:] = phase + leg_offsets
    sent = np.where(limited, np.clip(target, low, high), target)
    for m, a in zip(motors, sent, strict=True):
        m.setPosition(float(a))
_ = math
