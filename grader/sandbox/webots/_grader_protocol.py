"""Wire format between the grader and a controller child process (both sides import this).

This file is imported by the grader (as ``grader.sandbox.webots._grader_protocol``) and by
the Python child (as the top-level module ``_grader_protocol``, because the child puts this
folder first on ``sys.path``). It must therefore use the standard library only. A child in
another language (the C runtime) speaks the same frames; this docstring is its reference.

Two inherited pipes, never stdin/stdout (the student prints there). Every frame is a fixed
``struct`` layout, little-endian, no implicit padding, so one ``read``/``write`` per
direction and step moves a whole frame (all frames are far below ``PIPE_BUF``, so writes
are atomic). Version 3 (``MAGIC`` ``b"SGv3"``; 3 added the STEP frame's sample
offsets); offsets in bytes.

Time base (as Webots: ``salamander.wbt`` has ``basicTimeStep 4``)
    The world advances in basic time steps of ``HELLO.basic_time_step_ms`` (4 ms). A
    controller's ``wb_robot_step(duration)`` asks for ``duration`` ms; the grader answers
    at the first basic-step boundary at or after ``request time + duration`` (Webots'
    ``WbControlledWorld::waitForRobotWindowIfNeededAndCompleteStep``: ``requestTime +
    deltaTimeRequested <= time``), so the step lasts ``ceil(duration / 4) * 4`` ms: 32 ms
    is 8 physics steps, 16 ms is 4, 30 ms is 32 ms, 1 ms is 4 ms. The child sends the
    duration as the controller gave it and the grader does the rounding. Webots' C
    library sends the duration as an unsigned 32-bit number, so a negative ``duration``
    reaches it as ``duration mod 2**32`` (a wait beyond any run): the child does the same.
    ``duration == 0`` never crosses the pipe: in Webots ``wb_robot_step(0)`` is an
    immediate request that does not advance time and refreshes no sensor, so the child
    answers it itself (returns 0, time unchanged) and keeps the motor commands for the
    next real step.

grader -> child
    ``HELLO`` (260 bytes) once, before the student's code runs:
        0   4s   magic ``b"SGv3"``
        4   d    basic time step, ms (4.0)
        12  q    seed of the run (the child seeds ``random`` with it)
        20  10d  min position of each motor, rad (0 and 0: unlimited, as Webots reports)
        100 10d  max position of each motor, rad
        180 10d  max velocity of each motor, rad/s (the proto's ``maxVelocity``; also the
                 initial ``getVelocity()``, as ``motor.c`` sets velocity = max_velocity)
    ``READINGS`` (80 bytes) after each step the child asked for, ``TO_CHILD`` layout:
        0   B    tag ``READINGS`` (1), then 7 pad bytes
        8   d    simulated time at the end of the step, s (a multiple of 0.004)
        16  d    ds_left, m (the lookup table's output: 0..0.7)
        24  d    ds_right, m
        32  3d   GPS x, y, z of the head, m
        56  3d   GPS speed vector, m/s (world frame): the velocity of the head at the
                 GPS, as Webots' ``WbGps`` gives it (``dBodyGetPointVel``); the child's
                 ``getSpeed`` is its length
        Every sensor is read at every step; sampling periods, ``enable``/``disable``,
        NaN before the first sample and derived values (GPS speed) are the child's
        business, as Webots' libController keeps them. The child follows Webots'
        ``WbSensor`` schedule (a refresh at the first basic step at which the period has
        elapsed since the last one, from ``enable``) and, when a sensor's last refresh
        in the step falls before its end, says so in the STEP frame (below): that
        sensor's values are then the world's at that basic step, as Webots samples them.
    ``OVER`` (80 bytes, ``TO_CHILD`` layout, tag 2, the last time, zeros): the run has
        ended; ``wb_robot_step`` returns -1 from now on, without advancing.

child -> grader
    ``STEP`` (174 bytes, ``STEP_FRAME``): sent by every ``wb_robot_step(duration > 0)``
        0   B    tag ``STEP`` (1), then 3 pad bytes
        4   I    duration asked for, ms (1 .. 2**32-1; see the time base above)
        8   10d  target of each motor (``MOTOR_NAMES`` order), rad. A finite value is
                 position control (the grader clamps it to the motor's limits, as Webots
                 does). ``+inf``/``-inf`` is velocity control (Webots'
                 ``wb_motor_set_position(INFINITY)``): the motor turns at the velocity below.
                 NaN is never sent: Webots' ``wb_motor_set_position`` ignores a NaN with
                 an error message and keeps the previous target, and so must the child;
                 the grader ends a run that sends one (``invalid_command``).
        88  10d  velocity of each motor, rad/s, as last given to ``wb_motor_set_velocity``
                 (initially the max velocity). In position control the servo's speed is
                 capped at it (Webots' P servo: ``v = clamp(P * error, -|v|, |v|)``); in
                 velocity control the motor turns at it (signed). The grader caps it at
                 the motor's max velocity, as Webots' ``WbMotor::setVelocity`` does (the
                 child prints Webots' warning). NaN is never sent (``motor.c`` ignores a
                 NaN velocity with an error message).
        168 3H   sample offsets of ds_left, ds_right and the GPS: how many basic steps
                 before the end of this step the sensor's last refresh in it falls (0: at
                 the end, or no refresh in this step: the common case). Each must be less
                 than the step's basic steps; the grader reads that sensor's values at
                 that basic step.
        The control mode is therefore implied by the target (finite: position, infinite:
        velocity); torque control does not exist in the grader.
    ``NOTE``, ``ERROR``, ``EXIT``: ``TEXT_HEADER`` (8 bytes: tag B, 3 pad, byte count I),
        then that many bytes of UTF-8 text (``ERROR`` and ``EXIT`` carry JSON). These only
        add words to the grader's message; the grader decides the run's status from what
        it observes, never from what the child claims. ``NOTE`` texts the grader reads:
        ``ignored NaN: <motor>.setPosition(nan) at <file> line <n>`` (one per ignored NaN
        command, the first 5; a finding in the report), ``clamped position: <call> at
        <file> line <n>: too big requested position: <asked> > <limit>`` (or ``too low``;
        the first step that sent each motor beyond its limits: a note in the report; the
        C child names the call without the line) and ``Device "<name>" was not
        found on robot "Salamander" (at <file> line <n>; its devices: motor_1, ...)``
        (added to the message if a ``'NoneType' object has no attribute`` error follows).
        One note per frame.
"""

from __future__ import annotations

import struct

MAGIC = b"SGv3"
N_MOTORS = 10
#: Webots' ``basicTimeStep`` of ``salamander.wbt`` (ms): the only time base of the grader
BASIC_TIME_STEP_MS = 4

HELLO = struct.Struct("<4sdq10d10d10d")

# grader -> child: tag, 7 pad bytes, time, ds_left, ds_right, gps x, y, z, gps vx, vy, vz
TO_CHILD = struct.Struct("<B7x9d")
READINGS = 1
OVER = 2

# child -> grader: tag, 3 pad bytes, duration (ms), 10 targets, 10 velocities, 3 sample
# offsets.  Text frames reuse the first 8 bytes (tag, count = byte length of the text).
STEP_FRAME = struct.Struct("<B3xI10d10d3H")
#: the sample offsets of a step whose refreshes (if any) fall at its end
NO_SAMPLE_OFFSETS = (0, 0, 0)
TEXT_HEADER = struct.Struct("<B3xI")
STEP = 1
NOTE = 2
ERROR = 3
EXIT = 4
TEXT_TAGS = (NOTE, ERROR, EXIT)
#: the longest text frame the grader accepts; a longer one is a protocol violation
MAX_TEXT = 16_384
#: the EXIT payload of a script that returned (a constant: no json in the child's start-up)
EXIT_RETURNED = '{"kind": "returned"}'
#: the largest duration a STEP frame carries (Webots sends it as an unsigned 32-bit int)
MAX_DURATION_MS = 2**32 - 1


#: The 10 targets of every step, in this order: target_angle[0..9] of the handout.
#: (A copy of grader.world.robot_model.MOTORS: the child imports nothing of the grader;
#: a test keeps the two equal.)
MOTOR_NAMES = (
    "motor_1",
    "motor_2",
    "motor_3",
    "motor_4",
    "motor_5",
    "motor_6",
    "motor_leg_1",
    "motor_leg_2",
    "motor_leg_3",
    "motor_leg_4",
)
