"""Controllers made from the reference by one edit: typical student mistakes, and a
correct one a hair away from it.

Each is written at test time from ``reference/salamander_reference.py`` with the edit
given here, so it differs from the reference by exactly that edit and follows it when
the reference changes. An edit whose text does not occur exactly once in the reference
is an error, so an edit can never silently do nothing.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

REFERENCE = Path(__file__).resolve().parents[2] / "reference" / "salamander_reference.py"


@dataclass(frozen=True)
class Variant:
    """What the edit does, in a student's terms, and the (old, new) text replacements."""

    description: str
    edits: tuple[tuple[str, str], ...]


#: the reference with one typical student mistake each
MISTAKES: dict[str, Variant] = {
    "envelope_wrong_end": Variant(
        'The envelope grows toward the head: ((L - i)/L + b)/(1 + b).',
        (
            ('SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)',
             'SWIM_AMPL * (((L - i) / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)'),
        ),
    ),
    "frequency_doubled": Variant(
        'The swimming wave uses 2*phase: it beats at twice FREQUENCY.',
        (
            ('SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)',
             'SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + 2 * phase)'),
        ),
    ),
    "no_avoidance": Variant(
        'spine_offset is never computed.',
        (
            ('    spine_offset = eyeR_val - eyeL_val',
             '    spine_offset = 0.0'),
        ),
    ),
    "no_envelope": Variant(
        'The swimming wave has no (i/L + b)/(1 + b) envelope.',
        (
            ('SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)',
             'SWIM_AMPL * math.sin(2 * math.pi * i / L + phase)'),
        ),
    ),
    "no_hysteresis": Variant(
        'the given mode switch replaced by one threshold, WATER_LEVEL, both ways: it switches to swimming too early and back to walking too late.',
        (
            ('if locomotion == SWIM and elevation > WATER_LEVEL - 0.003:',
             'if locomotion == SWIM and elevation > WATER_LEVEL:'),
            ('elif locomotion == WALK and elevation < WATER_LEVEL - 0.015:',
             'elif locomotion == WALK and elevation < WATER_LEVEL:'),
        ),
    ),
    "offset_sign_flipped": Variant(
        'spine_offset = eyeL_val - eyeR_val: turns toward obstacles.',
        (
            ('    spine_offset = eyeR_val - eyeL_val',
             '    spine_offset = eyeL_val - eyeR_val'),
        ),
    ),
    "offset_some_joints": Variant(
        'The swimming wave adds spine_offset only on the first three joints.',
        (
            ('                + spine_offset',
             '                + (spine_offset if i < 3 else 0.0)'),
        ),
    ),
    "phase_increasing": Variant(
        'The phase update adds instead of subtracting: the swimming wave runs tail to head and the walking legs turn backward.',
        (
            ('phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0',
             'phase += FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0'),
        ),
    ),
    "phase_reset_on_walk": Variant(
        'on the switch back to walking phase is reset to 0 instead of taking target_angle[6]: the leg targets jump by many turns.',
        (
            ('phase = target_angle[6]  # the legs carry on from where they are',
             'phase = 0.0  # restart the phase'),
        ),
    ),
    "swim_legs_turning": Variant(
        'The swimming legs follow phase: they turn continuously instead of being parked.',
        (
            ('# TODO 3: the swimming legs.\n            target_angle[i] = phase - math.fmod(phase, 2.0 * math.pi)',
             '# TODO 3: the swimming legs.\n            target_angle[i] = phase'),
        ),
    ),
    "two_waves": Variant(
        'The swimming wave uses 4*pi/L: two waves along the body.',
        (
            ('SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)',
             'SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(4 * math.pi * i / L + phase)'),
        ),
    ),
    "walk_ampl_in_swim": Variant(
        'The swimming wave uses WALK_AMPL instead of SWIM_AMPL.',
        (
            ('SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)',
             'WALK_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)'),
        ),
    ),
    "walk_body_travelling": Variant(
        'The walking body uses the swimming travelling wave instead of a standing wave.',
        (
            ('target_angle[i] = WALK_AMPL * math.sin(phase) + spine_offset',
             'target_angle[i] = WALK_AMPL * math.sin(2 * math.pi * i / L + phase) + spine_offset'),
        ),
    ),
    "walk_legs_backward": Variant(
        'The walking legs turn backward (-phase).',
        (
            ('        target_angle[6] = phase\n        target_angle[7] = phase + math.pi\n        target_angle[8] = phase + math.pi\n        target_angle[9] = phase',
             '        target_angle[6] = -phase\n        target_angle[7] = -phase + math.pi\n        target_angle[8] = -phase + math.pi\n        target_angle[9] = -phase'),
        ),
    ),
    "walk_legs_in_phase": Variant(
        'All four walking legs are in phase.',
        (
            ('        target_angle[7] = phase + math.pi\n        target_angle[8] = phase + math.pi',
             '        target_angle[7] = phase\n        target_angle[8] = phase'),
        ),
    ),
    "walk_legs_swinging": Variant(
        'The walking legs swing back and forth (sin(phase)) instead of turning.',
        (
            ('        target_angle[6] = phase\n        target_angle[7] = phase + math.pi\n        target_angle[8] = phase + math.pi\n        target_angle[9] = phase',
             '        target_angle[6] = math.sin(phase)\n        target_angle[7] = math.sin(phase + math.pi)\n        target_angle[8] = math.sin(phase + math.pi)\n        target_angle[9] = math.sin(phase)'),
        ),
    ),
    "walk_body_no_offset": Variant(
        'The walking body leaves spine_offset out: WALK_AMPL*sin(phase) alone.',
        (
            ('target_angle[i] = WALK_AMPL * math.sin(phase) + spine_offset',
             'target_angle[i] = WALK_AMPL * math.sin(phase)'),
        ),
    ),
    "phase_frozen": Variant(
        'The phase update is left out: phase never changes, the robot never moves.',
        (
            ('    phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0',
             '    phase -= 0.0'),
        ),
    ),
    "phase_in_degrees": Variant(
        'The phase advances in degrees: phase -= FREQUENCY*360*CONTROL_STEP/1000 (57 times too big).',
        (
            ('phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0',
             'phase -= FREQUENCY * 360 * CONTROL_STEP / 1000.0'),
        ),
    ),
    "wavelength_sixth": Variant(
        'The wave term uses 2*pi/(L + 1): 60 degrees between joints instead of 72.',
        (
            ('SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)',
             'SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / (L + 1) + phase)'),
        ),
    ),
    "switch_thresholds_swapped": Variant(
        'The mode switch thresholds swapped: SWIM below WATER_LEVEL - 0.003, WALK above WATER_LEVEL - 0.015, so between the two it switches at every step.',
        (
            ('if locomotion == SWIM and elevation > WATER_LEVEL - 0.003:',
             'if locomotion == SWIM and elevation > WATER_LEVEL - 0.015:'),
            ('elif locomotion == WALK and elevation < WATER_LEVEL - 0.015:',
             'elif locomotion == WALK and elevation < WATER_LEVEL - 0.003:'),
        ),
    ),
    "envelope_unnormalised": Variant(
        'The envelope is not divided by (1 + b): the tail joints are driven into their limits.',
        (
            ('SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)',
             'SWIM_AMPL * (i / L + b) * math.sin(2 * math.pi * i / L + phase)'),
        ),
    ),
    "phase_wrapped": Variant(
        "the phase kept in [0, 2*pi) with phase %= 2*pi after its update: the swimming "
        "legs hold still backward (accepted), but the walking legs' targets jump back a "
        "whole turn each cycle, which the motors follow.",
        (
            ("    phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0\n",
             "    phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0\n"
             "    phase %= 2 * math.pi\n"),
        ),
    ),
    "wave_minus_phase": Variant(
        'The swimming wave subtracts phase: sin(2*pi*i/L - phase) runs tail to head.',
        (
            ('SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L + phase)',
             'SWIM_AMPL * ((i / L + b) / (1 + b)) * math.sin(2 * math.pi * i / L - phase)'),
        ),
    ),
}

#: correct controllers made the same way (full marks expected)
# (Not here: spine_offset = 0.5 * (eyeR_val - eyeL_val). In the world of issue 13, whose
# robot swims faster, that gentler gain touches the pool's wall at t = 14.2 s: graded on
# that outcome, it is not a controller that must get full marks.)
CORRECT: dict[str, Variant] = {
    "swim_legs_webots_sample_park": Variant(
        "the swimming legs parked as the Webots sample parks them, phase - fmod(phase, 2*pi) "
        "- pi/2: backward in Webots, accepted with a note.",
        (
            ('# TODO 3: the swimming legs.\n            target_angle[i] = phase - math.fmod(phase, 2.0 * math.pi)',
             '# TODO 3: the swimming legs.\n            target_angle[i] = phase - math.fmod(phase, 2.0 * math.pi) - math.pi / 2'),
        ),
    ),
    "trot_numbered_other_way": Variant(
        "the trot with the legs numbered the other way round: [phase+pi, phase, phase, "
        "phase+pi]; the handover still takes phase from target_angle[6].",
        (
            ("        target_angle[6] = phase\n        target_angle[7] = phase + math.pi\n"
             "        target_angle[8] = phase + math.pi\n        target_angle[9] = phase\n",
             "        target_angle[6] = phase + math.pi\n        target_angle[7] = phase\n"
             "        target_angle[8] = phase\n        target_angle[9] = phase + math.pi\n"),
        ),
    ),
    "pace_gait": Variant(
        "a pace (legs on one side in phase, [phase, phase+pi, phase, phase+pi]): the handout "
        "asks only for some phase difference between the legs.",
        (
            ("target_angle[8] = phase + math.pi\n        target_angle[9] = phase\n",
             "target_angle[8] = phase\n        target_angle[9] = phase + math.pi\n"),
        ),
    ),
    "four_beat_walk": Variant(
        "a four-beat walking gait instead of the trot (legs at 0, 180, 270, 90 degrees); "
        "the handout leaves the walking legs open, and assignment.yaml accepts it.",
        (
            ("target_angle[8] = phase + math.pi\n        target_angle[9] = phase\n",
             "target_angle[8] = phase + 1.5 * math.pi\n"
             "        target_angle[9] = phase + 0.5 * math.pi\n"),
        ),
    ),
    "frequency_perturbed": Variant(
        'the reference with FREQUENCY = 1.4000001 Hz (a 1e-7 change).',
        (
            ("FREQUENCY = 1.4  # Hz, the frequency f of the salamander's beating",
             "FREQUENCY = 1.4000001  # Hz, the frequency f of the salamander's beating"),
        ),
    ),
}


def source(name: str) -> str:
    """The controller's text: the reference with ``name``'s edits applied."""
    variant = MISTAKES.get(name) or CORRECT[name]
    text = REFERENCE.read_text()
    for old, new in variant.edits:
        count = text.count(old)
        if count != 1:
            raise ValueError(f"variant {name!r}: {old!r} occurs {count} times in the reference")
        text = text.replace(old, new)
    kind = "Mistake" if name in MISTAKES else "Correct alternative"
    return f'"""{kind} {name!r}: {variant.description}"""\n' + text.split('"""', 2)[2]


def write(name: str, folder: Path, filename: str | None = None) -> Path:
    """Write the controller ``name`` into ``folder`` (as ``name.py`` or ``filename``)."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / (filename or f"{name}.py")
    path.write_text(source(name))
    return path
