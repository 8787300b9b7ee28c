"""Student-like files whose first finding must name the root cause, in Python and in C.

Each is one realistic change from the reference (``reference/salamander_reference.py``
and ``.c``), written at test time, with the same mistake in both languages: a mistake
that makes other measurements meaningless (never in the mode, motors never commanded,
commands pinned at a joint limit, joints that do not move), a frequency slip that must
cost in the frequency parts only, and avoidance laws judged over their whole response
curve. An edit whose text does not occur exactly once is an error
(tests/tasks/test_root_causes.py grades them).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from tests.controllers.c_variants import C_REFERENCE, PY_REFERENCE, _apply

WAVE_PY = "SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)"
WAVE_C = "SWIM_AMPL * (((double)i / L + b) / (1 + b)) * sin(2 * M_PI * i / L + phase)"
OFFSET_PY = "    spine_offset = eyeR_val - eyeL_val\n"
OFFSET_C = "    spine_offset = eyeR_val - eyeL_val;\n"
PHASE_PY = "    phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0\n"
PHASE_C = "    phase -= FREQUENCY * 2 * M_PI * (double)CONTROL_STEP / 1000.0;\n"


@dataclass(frozen=True)
class Expectation:
    """What the check of ``task`` (alone, bench scenarios) must say."""

    task: str
    #: the code of the first finding (the first that costs points); None: none (passed)
    first: str | None
    #: codes no finding may have (a mistake it is not)
    never: frozenset[str] = frozenset()
    #: text no finding may hold (advice to change a term the numbers show right)
    never_says: tuple[str, ...] = ()
    #: codes that must be among the findings (notes included)
    also: frozenset[str] = frozenset()
    #: other tasks checked with it (their runs are in view)
    with_tasks: tuple[str, ...] = ()
    #: text the first finding must hold (the cause, in the student's terms)
    says: tuple[str, ...] = ()


@dataclass(frozen=True)
class Pair:
    description: str
    py: tuple[tuple[str, str], ...]
    c: tuple[tuple[str, str], ...]
    expect: tuple[Expectation, ...] = field(default_factory=tuple)


NO_LAG_ADVICE = ("(2*pi/L)*i inside sin",)

PAIRS: dict[str, Pair] = {
    "gps_wrong_coordinate": Pair(
        "The elevation read from the GPS's y coordinate, not z: the switch never sees the "
        "water, so the robot walks on a stand scripted below it.",
        (("elevation = gps.getValues()[2]", "elevation = gps.getValues()[1]"),),
        (("wb_gps_get_values(gps)[2]", "wb_gps_get_values(gps)[1]"),),
        (Expectation("swim_body_wave", "no_mode_transition", never_says=NO_LAG_ADVICE,
                     never=frozenset({"wrong_wavelength", "wave_reversed"})),
         Expectation("swim_legs", "no_mode_transition",
                     never=frozenset({"legs_not_parked"})))),
    "walking_expressions_also_in_swim": Pair(
        "The walking expressions run in swim mode too (Python: `or SWIM`, always true; C: "
        "a switch whose SWIM case falls through to WALK), overwriting the swimming ones.",
        (("    else:\n        for i in range(6):\n            # TODO 4",
          "    if locomotion == WALK or SWIM:\n        for i in range(6):\n            # TODO 4"),),
        (("    if (locomotion == SWIM) {\n", "    switch (locomotion) {\n    case SWIM: {\n"),
         ("    } else {\n      for (i = 0; i < 6; i++) {\n        /* TODO 4",
          "    }\n    case WALK: {\n      for (i = 0; i < 6; i++) {\n        /* TODO 4"),
         ("      target_angle[9] = phase;\n    }\n",
          "      target_angle[9] = phase;\n      break;\n    }\n    }\n")),
        (Expectation("swim_body_wave", "no_mode_transition", never_says=NO_LAG_ADVICE),)),
    "legs_never_sent": Pair(
        "The loop that sends the targets stops after the body: the legs never get one.",
        (("    for i in range(NUM_MOTORS):\n        angle = target_angle[i]",
          "    for i in range(6):\n        angle = target_angle[i]"),),
        (("    for (i = 0; i < NUM_MOTORS; i++) {\n      double angle",
          "    for (i = 0; i < 6; i++) {\n      double angle"),),
        # graded with walk_legs: legs never sent and legs held at 0 are one in swim mode,
        # and told apart by the walking runs (walking legs must turn)
        (Expectation("swim_legs", "motor_not_commanded", never=frozenset({"legs_held_still"}),
                     with_tasks=("walk_legs",)),
         Expectation("walk_legs", "motor_not_commanded", with_tasks=("swim_legs",)))),
    "swim_ampl_in_degrees": Pair(
        "SWIM_AMPL written in degrees (57.3): the body sits at its joint limits.",
        (("SWIM_AMPL = 1.0  #", "SWIM_AMPL = 57.3  #"),),
        (("#define SWIM_AMPL 1.0 ", "#define SWIM_AMPL 57.3"),),
        (Expectation("swim_body_wave", "commands_pinned", never_says=NO_LAG_ADVICE),
         Expectation("swim_legs", None),  # the legs are right: the body is not theirs
         Expectation("obstacle_avoidance", "commands_pinned",
                     never=frozenset({"turns_toward_obstacle", "offset_without_obstacle"})))),
    "envelope_without_b_integer": Pair(
        "The envelope written i / L without b, an integer division: only the tail moves.",
        ((WAVE_PY, "SWIM_AMPL * (i // L) * math.sin(2 * math.pi * i / L + phase)"),),
        ((WAVE_C, "SWIM_AMPL * (i / L) * sin(2 * M_PI * i / L + phase)"),),
        (Expectation("swim_body_wave", "wrong_amplitude_envelope", never_says=NO_LAG_ADVICE,
                     never=frozenset({"wrong_wavelength", "wave_reversed", "wrong_amplitude"})),
         )),
    "phase_updated_every_other_step": Pair(
        "A second robot.step per loop: the phase moves at half the rate.",
        ((PHASE_PY, PHASE_PY + "    robot.step(CONTROL_STEP)\n"),),
        ((PHASE_C, PHASE_C + "    wb_robot_step(CONTROL_STEP);\n"),),
        (Expectation("swim_body_wave", "wrong_frequency"),
         Expectation("swim_legs", None))),
    "if_based_avoidance": Pair(
        "spine_offset by if statements with a threshold of 0.4 m, between two of the "
        "scripted distances.",
        ((OFFSET_PY, "    if eyeL_val < 0.4:\n        spine_offset = 0.3\n"
                     "    elif eyeR_val < 0.4:\n        spine_offset = -0.3\n"
                     "    else:\n        spine_offset = 0.0\n"),),
        ((OFFSET_C, "    if (eyeL_val < 0.4)\n      spine_offset = 0.3;\n"
                    "    else if (eyeR_val < 0.4)\n      spine_offset = -0.3;\n"
                    "    else\n      spine_offset = 0.0;\n"),),
        (Expectation("obstacle_avoidance", None, also=frozenset({"bang_bang_avoidance"})),)),
    "linear_avoidance_pinned": Pair(
        "spine_offset = 10*(eyeR_val - eyeL_val): proportional, pinned at the joint limit "
        "for near obstacles.",
        ((OFFSET_PY, "    spine_offset = 10 * (eyeR_val - eyeL_val)\n"),),
        ((OFFSET_C, "    spine_offset = 10 * (eyeR_val - eyeL_val);\n"),),
        (Expectation("obstacle_avoidance", None, never=frozenset({"bang_bang_avoidance"})),)),
    # a wave that holds still: frozen in time (the phase never changes) against one
    # constant bend (no wave at all): only the first says the phase is at fault
    "phase_frozen_by_integer_division": Pair(
        "The phase step computed with an integer or floor division: it is 0, so the wave's "
        "expressions give one shape that never changes.",
        ((PHASE_PY, "    phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP // 1000\n"),),
        ((PHASE_C, "    phase -= FREQUENCY * 2 * M_PI * (CONTROL_STEP / 1000);\n"),),
        (Expectation("swim_body_wave", "no_motion", says=("phase must change",),
                     never_says=("write the swimming body wave",)),),
    ),
    "constant_bend_no_wave": Pair(
        "The swimming body expression replaced by a constant: every joint holds the same "
        "bend, and no wave is written.",
        ((WAVE_PY, "0.3"),),
        ((WAVE_C, "0.3"),),
        (Expectation("swim_body_wave", "no_motion", says=("write the swimming body wave",),
                     never_says=("phase must change",)),),
    ),
}


def write(name: str, folder: Path) -> tuple[Path, Path]:
    """The Python and the C file of ``name``, each in a folder of its own."""
    pair = PAIRS[name]
    py_dir, c_dir = folder / "py" / name, folder / "c" / name
    py_dir.mkdir(parents=True, exist_ok=True)
    c_dir.mkdir(parents=True, exist_ok=True)
    py = _apply(PY_REFERENCE.read_text(), pair.py, name)
    c = _apply(C_REFERENCE.read_text(), pair.c, name)
    py_path, c_path = py_dir / f"{name}.py", c_dir / f"{name}.c"
    py_path.write_text(f'"""Root-cause case {name!r}: {pair.description}"""\n'
                       + py.split('"""', 2)[2])
    c_path.write_text(f"/* Root-cause case {name!r}: {pair.description} */\n"
                      + c.split("*/", 1)[1])
    return py_path, c_path
