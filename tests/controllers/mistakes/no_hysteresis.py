"""Mistake "no_hysteresis": the given mode switch replaced by one threshold, WATER_LEVEL,
both ways: it switches to swimming too early and back to walking too late.

The reference solution with this one change (tests/tasks/test_mistakes.py).
"""

import math

from controller import Robot

# -- constants ------------------------------------------------------------------------
CONTROL_STEP = 32  # ms, the time between two passes of the main loop
FREQUENCY = 1.4  # Hz, the frequency f of the salamander's beating
SWIM_AMPL = 1.0  # rad, the amplitude A of the swimming wave
WALK_AMPL = 0.6  # rad, the amplitude of the walking bend
L = 5  # the body length in segments: the wave spans i = 0..L
b = 1  # the amplitude envelope parameter b
WATER_LEVEL = 0.0  # m, world elevation of the water surface

NUM_MOTORS = 10  # target_angle[0..5]: body, head to tail; [6..9]: legs
WALK = 0
SWIM = 1

MOTOR_NAMES = [
    "motor_1", "motor_2", "motor_3", "motor_4", "motor_5", "motor_6",
    "motor_leg_1", "motor_leg_2", "motor_leg_3", "motor_leg_4",
]

# -- devices --------------------------------------------------------------------------
robot = Robot()
motors = [robot.getDevice(name) for name in MOTOR_NAMES]
min_motor_position = [m.getMinPosition() for m in motors]
max_motor_position = [m.getMaxPosition() for m in motors]
ds_left = robot.getDevice("ds_left")
ds_right = robot.getDevice("ds_right")
gps = robot.getDevice("gps")
ds_left.enable(CONTROL_STEP)
ds_right.enable(CONTROL_STEP)
gps.enable(CONTROL_STEP)

# -- state ----------------------------------------------------------------------------
target_angle = [0.0] * NUM_MOTORS
phase = 0.0  # the variable phase: -2*pi*f*t
spine_offset = 0.0  # a bend added to the body to steer away from obstacles
locomotion = WALK

while robot.step(CONTROL_STEP) != -1:
    # -- read the sensors ---------------------------------------------------------------
    eyeL_val = ds_left.getValue()  # distance seen by the left eye, m (0.7: nothing)
    eyeR_val = ds_right.getValue()  # distance seen by the right eye, m
    elevation = gps.getValues()[2]  # height of the head, m

    # TODO 6 (Obstacle Avoidance): an obstacle on the left makes eyeL_val small, the
    # offset positive, and the robot bends away to the right.
    spine_offset = eyeR_val - eyeL_val

    # -- switch between WALK and SWIM (given) --------------------------------------------
    if locomotion == SWIM and elevation > WATER_LEVEL:
        locomotion = WALK
        phase = target_angle[6]  # the legs carry on from where they are
    elif locomotion == WALK and elevation < WATER_LEVEL:
        locomotion = SWIM
        for i in range(6, NUM_MOTORS):  # park the legs, pointing backwards
            target_angle[i] = phase - math.fmod(phase, 2.0 * math.pi)

    # TODO 1: the phase update (-2*pi*f*t).
    phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0

    if locomotion == SWIM:
        for i in range(6):
            # TODO 2: the swimming body wave.
            target_angle[i] = (
                SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)
                + spine_offset
            )
        for i in range(6, NUM_MOTORS):
            # TODO 3: the swimming legs.
            target_angle[i] = phase - math.fmod(phase, 2.0 * math.pi)
    else:
        for i in range(6):
            # TODO 4: the walking body.
            target_angle[i] = WALK_AMPL * math.sin(phase) + spine_offset
        # TODO 5: the walking legs: diagonal pairs in phase (a trot).
        target_angle[6] = phase
        target_angle[7] = phase + math.pi
        target_angle[8] = phase + math.pi
        target_angle[9] = phase

    # -- send target_angle to the motors, clamped to their limits (given) ---------------
    for i in range(NUM_MOTORS):
        angle = target_angle[i]
        low, high = min_motor_position[i], max_motor_position[i]
        if low != high:  # a motor reporting (0, 0) has no limits (the legs)
            angle = min(max(angle, low), high)
        motors[i].setPosition(angle)
