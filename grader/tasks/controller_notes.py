"""Findings about how the controller used Webots' API, added to every task it feeds.

They change no score: a control step other than the template's 32 ms is graded on what
it did (every analysis works from the recording's time stamps) and is only pointed out,
since the handout's formulas tie the phase increment to ``CONTROL_STEP``; a NaN command,
which Webots ignores with an error message (the motor keeps its previous target), is a
mistake worth knowing about even when the grade does not show it; a target beyond a
joint's limits, which Webots clamps with a ``too big requested position`` warning, is
worth knowing too: the joint did not go where the controller asked.
"""

from __future__ import annotations

from grader.tasks.context import TaskContext
from grader.tasks.result import Cause, Diagnostic

TEMPLATE_STEP_MS = 32
#: the codes of the notes below
NOTE_CODES: tuple[str, ...] = ("control_step", "ignored_nan", "clamped_position")


def controller_notes(ctx: TaskContext) -> list[Diagnostic]:
    """The notes for the runs this task feeds on (at most one of each kind)."""
    notes: list[Diagnostic] = []
    steps: dict[str, list[int]] = {}
    nans: dict[str, list[str]] = {}
    clamped: dict[str, list[str]] = {}
    #: what the API said of device names it did not know, in the runs with NaN commands
    missing: list[str] = []
    for name, run in sorted(ctx.runs.items()):
        taken = run.summary.get("control_steps_ms") or []
        if taken and taken != [TEMPLATE_STEP_MS]:
            steps[name] = list(taken)
        ignored = [n for n in run.summary.get("controller_notes") or []
                   if n.startswith("ignored NaN")]
        if ignored:
            nans[name] = ignored
            missing.extend(n.split(" (", 1)[0] for n in run.summary.get("controller_notes") or []
                           if n.startswith("Device ") and "was not found" in n)
        beyond = [n.split(": ", 1)[-1] for n in run.summary.get("controller_notes") or []
                  if n.startswith("clamped position: ")]
        if beyond:
            clamped[name] = beyond
    if steps:
        name, taken = next(iter(steps.items()))
        shown = " and ".join(f"{ms} ms" for ms in taken[:4])
        notes.append(Diagnostic(
            "control_step",
            f"In {name} your controller stepped {shown} per robot.step(), not the "
            f"template's {TEMPLATE_STEP_MS} ms. That is allowed (Webots' basic time step "
            f"is 4 ms) and it is graded on what it did; check that the phase increment "
            f"uses the same CONTROL_STEP as robot.step(CONTROL_STEP).",
            severity="info",
            measured={"control_steps_ms": steps}, expected={"control_steps_ms": [32]}))
    if nans:
        name, ignored = next(iter(nans.items()))
        notes.append(Diagnostic(
            "ignored_nan",
            f"In {name} your controller sent NaN to a motor ({ignored[0].split(': ', 1)[-1]}). "
            f"Webots ignores a NaN with an error message and the motor keeps its previous "
            f"target, as the grader did; "
            + (f"here the run also said: {missing[0]}. A misspelt device name gives tag 0 "
               "in C (None in Python), and a sensor read through it is NaN."
               if missing else "a NaN usually comes from a division by zero or from a "
               "sensor read before its first sample."),
            severity="warning", measured={"ignored": nans},
            cause=Cause("source", f"The run said: {missing[0]}.",
                        {"api_notes": sorted(set(missing))}) if missing else None))
    if clamped:
        name, beyond = next(iter(clamped.items()))
        shown = "; ".join(beyond[:3]) + ("; ..." if len(beyond) > 3 else "")
        notes.append(Diagnostic(
            "clamped_position",
            f"In {name} your controller asked for positions beyond the joints' limits "
            f"({shown}). Webots clamps such a target to the limit and warns \"too big "
            f"requested position\" on every step that sends it, as the grader did; the "
            f"joint stopped at its limit, not where the controller asked.",
            severity="info", measured={"clamped": clamped}))
    return notes
