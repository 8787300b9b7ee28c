"""Typical slips, each written twice: as an edit of the Python reference and of the C one.

Each is one realistic slip of the catalogue (grader/analysis/slips.py) or of the
source checks (grader/analysis/source_checks.py): the task whose finding it fails, the
finding's code, the slip the numbers must name (None: the numbers cannot tell it, and
nothing may be guessed) and the source rule that must point at the line (None: the
source shows nothing). ``not_advised`` lists text no finding of that task may contain:
advice about a term the numbers show right.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from tests.controllers import c_variants, variants

SIN_PY = "math.sin(2 * math.pi * i / L + phase)"
SIN_C = "sin(2 * M_PI * i / L + phase)"
WAVE_PY = c_variants.WAVE_PY
WAVE_C = c_variants.WAVE_C
LEGS_PY = ("        target_angle[6] = phase\n        target_angle[7] = phase + math.pi\n"
           "        target_angle[8] = phase + math.pi\n        target_angle[9] = phase")
LEGS_C = ("      target_angle[6] = phase;\n      target_angle[7] = phase + M_PI;\n"
          "      target_angle[8] = phase + M_PI;\n      target_angle[9] = phase;")
STAIR_PY = "phase - math.fmod(phase, 2 * math.pi)"
STAIR_C = "phase - fmod(phase, 2 * M_PI)"
LOOP_PY = "while robot.step(CONTROL_STEP) != -1:\n"
LOOP_C = "  while (wb_robot_step(CONTROL_STEP) != -1) {\n"


@dataclass(frozen=True)
class SlipVariant:
    description: str
    py_edits: tuple[tuple[str, str], ...]
    c_edits: tuple[tuple[str, str], ...]
    task: str
    code: str
    #: the catalogue's slip the numbers name, or None
    slip: str | None
    #: the source rule (clang-tidy check, compiler flag or AST rule) naming the line in
    #: (Python, C), or None for none
    source: tuple[str | None, str | None] = (None, None)
    not_advised: tuple[str, ...] = ()


SLIPS: dict[str, SlipVariant] = {
    "lag_L_minus_1": SlipVariant(
        "(2*pi/(L - 1))*i: 90 deg between joints.",
        ((SIN_PY, SIN_PY.replace("/ L", "/ (L - 1)")),),
        ((SIN_C, SIN_C.replace("/ L", "/ (L - 1)")),),
        "swim_body_wave", "wrong_wavelength", "L_minus_1",
        not_advised=("FREQUENCY*2*pi", "SWIM_AMPL =")),
    "lag_in_degrees": SlipVariant(
        "360/L in sin(): degrees for radians in the lag term.",
        ((SIN_PY, "math.sin(360 * i / L + phase)"),),
        ((SIN_C, "sin(360.0 * i / L + phase)"),),
        "swim_body_wave", "wrong_wavelength", "lag_degrees_for_radians"),
    "envelope_integer_division": SlipVariant(
        "i / L in the envelope as an integer division.",
        ((WAVE_PY, WAVE_PY.replace("((i / L + b) / (1 + b))", "((i // L + b) / (1 + b))")),),
        ((WAVE_C, WAVE_C.replace("(((double)i / L + b) / (1 + b))",
                                 "((i / L + b) / (1.0 + b))")),),
        "swim_body_wave", "wrong_amplitude_envelope", "integer_division_i_over_L",
        source=("floor-division-in-factor", "bugprone-integer-division"),
        not_advised=("(2*pi/L)*i inside", "phase -= FREQUENCY")),
    "sign_flipped_joint": SlipVariant(
        "The third body joint's command negated.",
        ((WAVE_PY, "(-1 if i == 2 else 1) * " + WAVE_PY),),
        ((WAVE_C, "(i == 2 ? -1 : 1) * " + WAVE_C),),
        "swim_body_wave", "waveform_mismatch", "sign_flipped_3",
        not_advised=("term nearest its tolerance", "FREQUENCY*2*pi*CONTROL_STEP/1000, and")),
    "second_robot_step": SlipVariant(
        "A second robot.step() per pass of the loop.",
        ((LOOP_PY, LOOP_PY + "    robot.step(CONTROL_STEP)\n"),),
        ((LOOP_C, LOOP_C + "    wb_robot_step(CONTROL_STEP);\n"),),
        "swim_body_wave", "wrong_frequency", "second_robot_step",
        not_advised=("The phase update is", "2*phase")),
    "left_eye_only": SlipVariant(
        "spine_offset from the left eye alone.",
        ((c_variants.OFFSET_PY, "    spine_offset = 0.7 - eyeL_val"),),
        ((c_variants.OFFSET_C, "    spine_offset = 0.7 - eyeL_val;"),),
        "obstacle_avoidance", "no_avoidance", "left_eye_only",
        not_advised=("abs()",)),
    "walk_legs_staircase": SlipVariant(
        "The swimming legs' staircase on the walking legs.",
        ((LEGS_PY, LEGS_PY.replace("= phase", f"= {STAIR_PY}")),),
        ((LEGS_C, LEGS_C.replace("= phase", f"= {STAIR_C}")),),
        "walk_legs", "legs_not_rotating", "swim_staircase_in_walk",
        not_advised=("+phase, not -phase",)),
    "gain_integer_division": SlipVariant(
        "A gain of 2/3 on the eyes' difference, written as an integer division: 0.",
        ((c_variants.OFFSET_PY, "    spine_offset = (2 // 3) * (eyeR_val - eyeL_val)"),),
        (("#define NUM_MOTORS 10", "#define GAIN 2 / 3\n#define NUM_MOTORS 10"),
         (c_variants.OFFSET_C, "    spine_offset = GAIN * (eyeR_val - eyeL_val);")),
        "obstacle_avoidance", "no_avoidance", None,
        source=("floor-division-in-factor", "bugprone-integer-division"),
        not_advised=("abs()", "eyeL_val - eyeR_val")),
    "lag_integer_division": SlipVariant(
        "i / L * 2 * pi inside sin(): an integer division, 0 for every joint.",
        ((SIN_PY, "math.sin(i // L * 2 * math.pi + phase)"),),
        ((SIN_C, "sin(i / L * 2 * M_PI + phase)"),),
        "swim_body_wave", "wrong_wavelength", None,
        source=("floor-division-in-factor", "bugprone-integer-division")),
    "swim_amplitude_in_walk": SlipVariant(
        "SWIM_AMPL in the walking body.",
        (("WALK_AMPL * math.sin(phase) + spine_offset",
          "SWIM_AMPL * math.sin(phase) + spine_offset"),),
        (("WALK_AMPL * sin(phase) + spine_offset", "SWIM_AMPL * sin(phase) + spine_offset"),),
        "walk_body", "wrong_amplitude", "swim_amplitude_in_walk",
        not_advised=("FREQUENCY =", "leave out the (2*pi/L)*i")),
    "walk_leg_sign_flipped": SlipVariant(
        "-phase on the second walking leg.",
        (("        target_angle[7] = phase + math.pi\n",
          "        target_angle[7] = -phase + math.pi\n"),),
        (("      target_angle[7] = phase + M_PI;\n", "      target_angle[7] = -phase + M_PI;\n"),),
        "walk_legs", "walks_backward", "legs_sign_flipped_2",
        not_advised=("turns per second; expected one",)),
    "switch_thresholds_swapped": SlipVariant(
        "The mode switch's two thresholds swapped.",
        (("elevation > WATER_LEVEL - 0.003", "elevation > WATER_LEVEL - 0.015"),
         ("elevation < WATER_LEVEL - 0.015", "elevation < WATER_LEVEL - 0.003")),
        (("elevation > WATER_LEVEL - 0.003", "elevation > WATER_LEVEL - 0.015"),
         ("elevation < WATER_LEVEL - 0.015", "elevation < WATER_LEVEL - 0.003")),
        "amphibious_course", "wrong_switch_elevation", "switch_thresholds_swapped"),
}


def _apply(text: str, edits: tuple[tuple[str, str], ...], name: str) -> str:
    for old, new in edits:
        count = text.count(old)
        if count != 1:
            raise ValueError(f"slip variant {name!r}: {old!r} occurs {count} times")
        text = text.replace(old, new)
    return text


def write(name: str, folder: Path) -> tuple[Path, Path]:
    """Write the Python and the C form of slip ``name`` into folders of their own."""
    v = SLIPS[name]
    py_dir, c_dir = folder / "py" / name, folder / "c" / name
    py_dir.mkdir(parents=True, exist_ok=True)
    c_dir.mkdir(parents=True, exist_ok=True)
    py = _apply(variants.REFERENCE.read_text(), v.py_edits, name)
    c = _apply(c_variants.C_REFERENCE.read_text(), v.c_edits, name)
    py_path, c_path = py_dir / f"{name}.py", c_dir / f"{name}.c"
    py_path.write_text(f'"""Slip {name!r}: {v.description}"""\n' + py.split('"""', 2)[2])
    c_path.write_text(f"/* Slip {name!r}: {v.description} */\n" + c.split("*/", 1)[1])
    return py_path, c_path
