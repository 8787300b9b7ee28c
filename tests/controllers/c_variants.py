"""C controllers made from the C reference by one edit: the suite's mistakes in C, and
the mistakes only C makes (the pitfalls the handout's ``(double)`` guards against).

Each is written at test time from ``reference/salamander_reference.c`` with its edit,
as :mod:`tests.controllers.variants` does for Python; an edit whose text does not occur
exactly once is an error. Each has a *Python twin* that makes the same mistake:

* for :data:`PORTS`, the Python mistake of the same name in ``variants.MISTAKES``;
* for :data:`PITFALLS`, a Python edit of the Python reference given here (integer
  division is ``//`` in Python, ``abs`` on a double is ``int(abs(...))``, ``if (a = b)``
  is ``if (a := b)``).

The C file and its twin send bit-identical commands, so the same check must catch
both (tests/tasks/test_c_mistakes.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from tests.controllers import variants

ROOT = Path(__file__).resolve().parents[2]
C_REFERENCE = ROOT / "reference" / "salamander_reference.c"
PY_REFERENCE = variants.REFERENCE

PHASE_C = "phase -= FREQUENCY * 2 * M_PI * (double)CONTROL_STEP / 1000.0;"
PHASE_PY = "phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0"
WAVE_C = "SWIM_AMPL * (((double)i / L + b) / (1 + b)) * sin(2 * M_PI * i / L + phase)"
WAVE_PY = "SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)"
OFFSET_C = "    spine_offset = eyeR_val - eyeL_val;"
OFFSET_PY = "    spine_offset = eyeR_val - eyeL_val"


@dataclass(frozen=True)
class CVariant:
    """One edit of the C reference, the task whose check catches it, and its twin."""

    description: str
    edits: tuple[tuple[str, str], ...]
    #: the Python twin: a name of variants.MISTAKES (PORTS) or of PY_TWINS (PITFALLS)
    twin: str
    #: the task and the finding code that name the mistake
    task: str
    code: str
    #: a compiler warning the edit draws (its flag), "" when none
    warning: str = ""


#: the Python suite's mistakes, in C
PORTS: dict[str, CVariant] = {
    "phase_increasing": CVariant(
        "The phase update adds instead of subtracting.",
        ((PHASE_C, PHASE_C.replace("phase -=", "phase +=")),),
        "phase_increasing", "swim_body_wave", "wave_reversed"),
    "frequency_doubled": CVariant(
        "The swimming wave uses 2*phase.",
        ((WAVE_C, WAVE_C.replace("+ phase)", "+ 2 * phase)")),),
        "frequency_doubled", "swim_body_wave", "wrong_frequency"),
    "no_envelope": CVariant(
        "The swimming wave has no envelope.",
        ((WAVE_C, "SWIM_AMPL * sin(2 * M_PI * i / L + phase)"),),
        "no_envelope", "swim_body_wave", "wrong_amplitude_envelope"),
    "two_waves": CVariant(
        "The swimming wave uses 4*pi/L.",
        ((WAVE_C, WAVE_C.replace("sin(2 * M_PI", "sin(4 * M_PI")),),
        "two_waves", "swim_body_wave", "wrong_wavelength"),
    "walk_legs_in_phase": CVariant(
        "All four walking legs are in phase.",
        (("      target_angle[7] = phase + M_PI;\n      target_angle[8] = phase + M_PI;",
          "      target_angle[7] = phase;\n      target_angle[8] = phase;"),),
        "walk_legs_in_phase", "walk_legs", "wrong_gait_phase"),
    "offset_sign_flipped": CVariant(
        "spine_offset = eyeL_val - eyeR_val: turns toward obstacles.",
        ((OFFSET_C, "    spine_offset = eyeL_val - eyeR_val;"),),
        "offset_sign_flipped", "obstacle_avoidance", "turns_toward_obstacle"),
}

#: the mistakes only C makes, each with its Python twin in PY_TWINS
PITFALLS: dict[str, CVariant] = {
    "integer_division_phase": CVariant(
        "CONTROL_STEP / 1000 without (double): an integer division, 0, so the phase never "
        "moves.",
        ((PHASE_C, "phase -= FREQUENCY * 2 * M_PI * (CONTROL_STEP / 1000);"),),
        "integer_division_phase", "swim_body_wave", "no_motion"),
    "integer_division_i_over_l": CVariant(
        "i / L with an integer i: 0 for every joint but the last, so the envelope is 0 or 1.",
        ((WAVE_C, WAVE_C.replace("(((double)i / L + b) / (1 + b))", "((i / L + b) / (1 + b))")),),
        "integer_division_i_over_l", "swim_body_wave", "wrong_amplitude_envelope"),
    "integer_division_one_over_one_plus_b": CVariant(
        "The envelope written with 1 / (1 + b): an integer division, 0, so the swimming wave "
        "is flat.",
        ((WAVE_C, WAVE_C.replace("(((double)i / L + b) / (1 + b))",
                                 "(((double)i / L + b) * (1 / (1 + b)))")),),
        "integer_division_one_over_one_plus_b", "swim_body_wave", "no_motion"),
    "abs_on_a_double": CVariant(
        "abs() (for ints) on the eyes' difference: it truncates to 0, so the robot never "
        "steers.",
        (("#include <math.h>\n", "#include <math.h>\n#include <stdlib.h>\n"),
         (OFFSET_C, "    spine_offset = abs(eyeR_val - eyeL_val);")),
        "abs_on_a_double", "obstacle_avoidance", "no_avoidance", warning="-Wabsolute-value"),
    "assignment_for_comparison": CVariant(
        "if (locomotion = SWIM): an assignment, always true, so the robot swims on land.",
        (("    if (locomotion == SWIM) {", "    if (locomotion = SWIM) {"),),
        "assignment_for_comparison", "walk_body", "no_motion", warning="-Wparentheses"),
}

#: Python twins of the pitfalls: edits of the Python reference
PY_TWINS: dict[str, variants.Variant] = {
    "integer_division_phase": variants.Variant(
        "CONTROL_STEP // 1000: the phase never moves.",
        ((PHASE_PY, "phase -= FREQUENCY * 2 * math.pi * (CONTROL_STEP // 1000)"),)),
    "integer_division_i_over_l": variants.Variant(
        "i // L and // (1 + b): the envelope is 0 or 1.",
        ((WAVE_PY, WAVE_PY.replace("((i / L + b) / (1 + b))", "((i // L + b) // (1 + b))")),)),
    "integer_division_one_over_one_plus_b": variants.Variant(
        "1 // (1 + b): a flat wave.",
        ((WAVE_PY, WAVE_PY.replace("((i / L + b) / (1 + b))", "((i / L + b) * (1 // (1 + b)))")),)),
    "abs_on_a_double": variants.Variant(
        "int(abs(...)): spine_offset is always 0.",
        ((OFFSET_PY, "    spine_offset = int(abs(eyeR_val - eyeL_val))"),)),
    "assignment_for_comparison": variants.Variant(
        "if (locomotion := SWIM): always swimming.",
        (("    if locomotion == SWIM:\n        for i in range(6):\n            # TODO 2",
          "    if (locomotion := SWIM):\n        for i in range(6):\n            # TODO 2"),)),
}

ALL: dict[str, CVariant] = {**PORTS, **PITFALLS}


def _apply(text: str, edits: tuple[tuple[str, str], ...], name: str) -> str:
    for old, new in edits:
        count = text.count(old)
        if count != 1:
            raise ValueError(f"variant {name!r}: {old!r} occurs {count} times in the reference")
        text = text.replace(old, new)
    return text


def c_source(name: str) -> str:
    """The C controller's text: the C reference with ``name``'s edits."""
    variant = ALL[name]
    body = _apply(C_REFERENCE.read_text(), variant.edits, name)
    return f"/* C mistake {name!r}: {variant.description} */\n" + body.split("*/", 1)[1]


def twin_source(name: str) -> str:
    """The Python twin's text."""
    if name in PY_TWINS:
        body = _apply(PY_REFERENCE.read_text(), PY_TWINS[name].edits, name)
        return f'"""Python twin of the C mistake {name!r}."""\n' + body.split('"""', 2)[2]
    return variants.source(ALL[name].twin)


def write(name: str, folder: Path) -> tuple[Path, Path]:
    """Write the C variant and its Python twin into their own folders of ``folder``."""
    c_dir, py_dir = folder / "c" / name, folder / "py" / name
    c_dir.mkdir(parents=True, exist_ok=True)
    py_dir.mkdir(parents=True, exist_ok=True)
    c_path, py_path = c_dir / f"{name}.c", py_dir / f"{name}.py"
    c_path.write_text(c_source(name))
    py_path.write_text(twin_source(name))
    return c_path, py_path
