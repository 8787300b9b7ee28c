"""Salamander controller: the coursework template (Python version of the handout's C template).

There are two modes of locomotion, WALK and SWIM. This template manages the transition
between them (from the GPS elevation, as the Webots sample does) and sends your
``target_angle`` values to the motors. You write the six TODO blocks, numbered in the
handout's order; TODO 6 (obstacle avoidance) sits at the top of the loop because the
offset must be known before the body angles are computed, but do it last, as the
handout does.

Runs unchanged in Webots (it only uses ``from controller import Robot``) and in
salamander-grader: ``salamander-grader run salamander.py --scenario swim_open_water``.
As shipped, the robot does not move.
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

    # TODO 6 (Obstacle Avoidance; do it last): compute spine_offset.
    # The salamander has two eyes and these give you a signal eyeL_val and eyeR_val.
    # Work out how to use these to get the salamander to bend in the correct way to
    # avoid the walls. HINT: Do not use if(...)'s. It's really quite simple.

    # -- switch between WALK and SWIM (given) --------------------------------------------
    if locomotion == SWIM and elevation > WATER_LEVEL - 0.003:
        locomotion = WALK
        phase = target_angle[6]  # the legs carry on from where they are
    elif locomotion == WALK and elevation < WATER_LEVEL - 0.015:
        locomotion = SWIM
        for i in range(6, NUM_MOTORS):  # park the legs, pointing backwards
            target_angle[i] = phase - math.fmod(phase, 2.0 * math.pi)

    # TODO 1: the phase update (-2*pi*f*t).
    # This corresponds to the variable phase: decrease it by
    # FREQUENCY * 2 * pi * CONTROL_STEP / 1000.0 on every pass of the main loop
    # (the last term is the time interval between each pass of the main loop).

    if locomotion == SWIM:
        for i in range(6):
            # TODO 2: the swimming body wave, target_angle[i] for the body (i = 0..5).
            # A travelling sine wave y(x, t) = A ((x/L + b)/(1 + b)) sin((2 pi / L) x - 2 pi f t):
            # (2 * pi / L) * i plays the role of (2 pi / L) x, phase is -2 pi f t,
            # use i in place of x and SWIM_AMPL for A, and add spine_offset.
            pass
        for i in range(6, NUM_MOTORS):
            # TODO 3: the swimming legs, target_angle[i] for the legs (i = 6, 7, 8, 9).
            # They should rotate quickly then point backwards on each cycle of motion:
            # phase - fmod(phase, 2.0 * pi) (use math.fmod).
            pass
    else:
        for i in range(6):
            # TODO 4: the walking body: just a bend, not a travelling wave.
            # target_angle[i] = WALK_AMPL * sin(phase) + spine_offset
            pass
        # TODO 5: the walking legs. They will all rotate, but there will be some phase
        # difference between them; use phase:
        # target_angle[6] = ...
        # target_angle[7] = ...
        # target_angle[8] = ...
        # target_angle[9] = ...

    # -- send target_angle to the motors, clamped to their limits (given) ---------------
    for i in range(NUM_MOTORS):
        angle = target_angle[i]
        low, high = min_motor_position[i], max_motor_position[i]
        if low != high:  # a motor reporting (0, 0) has no limits (the legs)
            angle = min(max(angle, low), high)
        motors[i].setPosition(angle)
