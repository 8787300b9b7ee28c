"""Wire format between the grader and a controller child process (both sides import this).

This file is imported by the grader (as ``grader.sandbox.webots._grader_protocol``) and by
the child (as the top-level module ``_grader_protocol``, because the child puts this folder
first on ``sys.path``). It must therefore use the standard library only.

Two inherited pipes, never stdin/stdout (the student prints there). Every frame is a fixed
``struct`` layout, little-endian, so one ``os.read``/``os.write`` per direction and step
moves a whole frame (all frames are far below ``PIPE_BUF``, so writes are atomic):

grader -> child
    ``HELLO`` once, before the student's code runs: magic, basic time step (ms), seed,
    the 10 motors' min and max positions.
    ``READINGS`` after each simulated step: simulated time and the sensor values.
    ``OVER``: the run has ended; ``Robot.step`` returns -1 from now on.

child -> grader
    ``STEP``: the 10 motor targets (float64, ``target_angle`` order) and how many 32 ms
    control steps they are for.
    ``NOTE``, ``ERROR``, ``EXIT``: a header with a byte count, then UTF-8 text (``ERROR``
    and ``EXIT`` carry JSON). These only add words to the grader's message; the grader
    decides the run's status from what it observes, never from what the child claims.
"""

from __future__ import annotations

import struct

MAGIC = b"SGv1"
N_MOTORS = 10

HELLO = struct.Struct("<4sdq10d10d")

# grader -> child: tag, 7 pad bytes, time, ds_left, ds_right, gps x, y, z
TO_CHILD = struct.Struct("<B7x6d")
READINGS = 1
OVER = 2

# child -> grader: tag, 3 pad bytes, count, 10 targets.  Text frames reuse the first 8 bytes
# (tag, count = byte length of the text that follows).
STEP_FRAME = struct.Struct("<B3xI10d")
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
