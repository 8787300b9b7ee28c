"""Task obstacle_avoidance: spine_offset from the eyes, on the bench and in walled worlds.

Bench runs with scripted eyes give the offset per body joint for each (eyeL_val,
eyeR_val) pair (grader.analysis.avoidance); world runs give wall contacts. A positive
offset bends the body so the robot turns right (clockwise seen from above), so an
obstacle on the left (eyeL_val small) must give a positive offset.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grader.analysis.avoidance import EyeSegment, eye_segments, wave_frequency
from grader.analysis.median import median
from grader.tasks.context import BODY, BODY_LIMIT_RAD, ScenarioRun, TaskContext
from grader.tasks.definition import TaskDefinition
from grader.tasks.figures import path_figure
from grader.tasks.result import Diagnostic, Figure, Series, TaskResult
from grader.tasks.scoring import Scorecard
from grader.tasks.spec import NONNEGATIVE, TaskOption, TaskSpec
from grader.world.recording import MODE_NAMES, MOTOR_NAMES, WALK

DESCRIPTION = (
    "On the stand, with scripted eye readings, spine_offset (added to every body joint "
    "target_angle[0..5]) must be 0 when both eyes see nothing (their open-space reading), "
    "positive (turn right) with an obstacle on the left and negative with one on the right, "
    "at least as large when the obstacle is nearer, and the same on all six joints, in both "
    "modes. The offset is the change of the body commands that seeing something makes, "
    "against your controller seeing nothing at the same phase (the clear run on the stand), "
    "where no command is at a joint limit: a wrong wave costs nothing here. In swim_wall "
    "and the walled pool (swim_pool) the robot must turn away and never touch a wall. "
    "walk_wall is shown (path, contacts) but carries no points by default: walking with "
    "the handout's C-shaped body is chaotic, so whether the robot meets the wall there is "
    "chance; the avoidance law in walk mode is judged on the stand instead. An "
    "if-based (bang-bang) response gets an advisory note: the handout's hint is to do "
    "without if statements."
)

AVOIDANCE_OPTIONS: dict[str, TaskOption] = {
    "bang_bang_penalty": TaskOption(
        default=0.0, schema=NONNEGATIVE, convert=float,
        meaning="points taken for an on/off (if-based) response; 0: an advisory note"),
}

#: what each part checks, in the handout's terms (the rubric's words)
PART_MEANINGS: dict[str, str] = {
    "zero_when_clear": "spine_offset is 0 when both eyes see nothing (clear_offset_rad)",
    "turns_away": "spine_offset is positive for an obstacle on the left and negative for one on "
        "the right (min_response_rad)",
    "grows_with_nearness": "the bend is at least as large when the obstacle is nearer "
        "(growth_min_rad)",
    "all_joints": "the offset is added to all six body joints (joint_ratio_min)",
    "world_avoids_walls": "swimming among walls, the robot never touches one (max_wall_contacts)",
    "walking_avoids_walls": "walking towards a wall, the robot does not touch it "
        "(max_wall_contacts; chance with the handout's body)",
}
SPEC = TaskSpec(
    id="obstacle_avoidance",
    title="Obstacle avoidance",
    points=20,
    prerequisites=("swim_body_wave", "walk_body", "walk_legs"),
    weights={
        "zero_when_clear": 1,
        "turns_away": 1,
        "grows_with_nearness": 1,
        "all_joints": 1,
        # swimming worlds (deterministic): no wall contact
        "world_avoids_walls": 1,
        # walking worlds: reported, no points by default (walking with the
        # handout's C-shaped body is chaotic: contact or not is chance)
        "walking_avoids_walls": 0,
    },
    tolerances={
        "clear_offset_rad": (0.05, "largest offset allowed when both eyes see nothing"),
        "min_response_rad": (0.05, "smallest offset that counts as a response"),
        "growth_min_rad": (0.03, "offset increase needed from far to near"),
        "joint_ratio_min": (0.6, "smallest joint offset / largest joint offset"),
        "bang_bang_ratio": (0.85, "far/near offset ratio above which it is bang-bang"),
        "max_wall_contacts": (0.0, "control steps in contact with a wall"),
    },
    options=AVOIDANCE_OPTIONS,
    world_parts=("world_avoids_walls", "walking_avoids_walls"),
    part_meanings=PART_MEANINGS,
)


def _segments(ctx: TaskContext, run: ScenarioRun) -> list[tuple[str, EyeSegment]]:
    """The run's stretches of constant eye readings, each with its offset per joint,
    measured against the clear bench run in the same mode (the same controller seeing
    nothing at the same phase) where there is one."""
    rec = run.recording
    assert rec is not None
    w = run.window(ctx.settle_s)
    body = rec.commanded[:, :6]
    f = wave_frequency(rec.t[w], body[w])
    main = run.main_mode(ctx.settle_s)
    mode = MODE_NAMES.get(main if main is not None else WALK, "walk")
    clear = ctx.clear_bench(main) if main is not None else None
    baseline = None
    if clear is not None and clear[0] is not run and clear[0].recording is not None:
        baseline = clear[0].recording.commanded[:, :6]
    segs = eye_segments(rec.t, rec.eyes, body, f, open_reading=ctx.open_eye_reading(),
                        baseline=baseline, after_s=ctx.settle_s, limit=BODY_LIMIT_RAD)
    return [(mode, s) for s in segs]


def _eye_figure(run: ScenarioRun) -> Figure:
    rec = run.recording
    assert rec is not None
    body_mean = rec.commanded[:, :6].mean(axis=1)
    return Figure(
        title=f"{run.name}: eye readings and body commands",
        kind="timeseries",
        panels=[
            [Series("eyeL_val", rec.t, rec.eyes[:, 0], "other"),
             Series("eyeR_val", rec.t, rec.eyes[:, 1], "other")],
            [Series("mean body command (yours)", rec.t, body_mean, "student"),
             Series("eyeR_val - eyeL_val (reference offset)", rec.t,
                    rec.eyes[:, 1] - rec.eyes[:, 0], "reference")],
        ],
        panel_titles=["eye readings (m)", "spine offset (rad)"],
    )


@dataclass(frozen=True)
class _Bench:
    """The bench runs' eye segments, sorted for the components."""

    #: (mode, segment) with nothing in sight
    clear: list[tuple[str, EyeSegment]]
    #: (mode, segment) with an obstacle on one side
    sided: list[tuple[str, EyeSegment]]
    #: the sided segments whose offset is a response at all
    responding: list[tuple[str, EyeSegment]]
    #: (mode, side) -> its sided segments
    groups: dict[tuple[str, str], list[EyeSegment]]
    tol: dict[str, float]


def _zero_when_clear(ctx: TaskContext, card: Scorecard, b: _Bench) -> None:
    """No bend when nothing is in sight: the constant part of the commands, which can be
    told from the wave only when the wave moves; a wave that does not is graded in its
    own task, and this part earns what that task earned."""
    tol, clear = b.tol, b.clear
    open_reading = ctx.open_eye_reading()
    still = sorted({m for m, s in clear if s.method == "fit" and s.wave_hz <= 0})
    clear = [(m, s) for m, s in clear if m not in still]
    body_task = {"swim": "swim_body_wave", "walk": "walk_body"}
    failed = [body_task[m] for m in still if body_task[m] in ctx.failed_prerequisites]
    judged = not failed
    if failed:
        card.not_judged("zero_when_clear", (
            f"'zero_when_clear' is not judged: the body wave does not move on the stand in "
            f"{', '.join(still)} mode, so a bend cannot be told from it."),
            ctx.earned(failed), cause=card.cause(failed))
    worst_clear = max((float(np.nanmax(np.abs(s.offsets))) for _, s in clear), default=0.0)
    if judged:
        card.check("zero_when_clear", worst_clear <= tol["clear_offset_rad"], Diagnostic(
            "offset_without_obstacle",
            f"With both eyes reading {open_reading:.2f} (nothing in sight) the body is bent by "
            f"up to {worst_clear:.3f} rad: spine_offset must be 0 then (eyeR_val - eyeL_val "
            "is).",
            measured={"offset_rad": round(worst_clear, 4)},
            expected={"max_offset_rad": tol["clear_offset_rad"]}))


def _turns_away(card: Scorecard, b: _Bench) -> None:
    """Away from the obstacle, and a response to the nearest obstacle of each mode and
    side (nearness is compared only among the scripted readings: no fixed distance)."""
    minr, responding, groups = b.tol["min_response_rad"], b.responding, b.groups

    def expected_sign(s: EyeSegment) -> float:
        return 1.0 if s.side == "left" else -1.0

    # a segment the limits pin shows the limit's sign, not the law's
    toward = [(m, s) for m, s in responding
              if not s.pinned and np.sign(s.mean_offset) != expected_sign(s)]
    weak = [(m, max(g, key=lambda s: s.nearness)) for (m, _), g in sorted(groups.items())
            if abs(max(g, key=lambda s: s.nearness).mean_offset) < minr]
    example = toward[0][1] if toward else (weak[0][1] if weak else None)
    if toward:
        diag = Diagnostic(
            "turns_toward_obstacle",
            f"spine_offset has the wrong sign: with an obstacle on the {example.side} "
            f"(eyeL_val = {example.left:.2f}, eyeR_val = {example.right:.2f}) it is "
            f"{example.mean_offset:+.3f} rad, which turns the robot toward it. A positive offset "
            "turns right, so an obstacle on the left needs a positive offset: "
            "spine_offset = eyeR_val - eyeL_val, not eyeL_val - eyeR_val.",
            measured={"offset_rad": round(example.mean_offset, 4)},
            expected={"sign": "+" if example.side == "left" else "-"})
    elif weak:
        m, ex = weak[0]
        answered = sorted({mm for mm, _ in responding})
        also = (f" (it does in {', '.join(answered)} mode: add spine_offset to the {m}ing body "
                "expressions too)" if answered and m not in answered else "")
        diag = Diagnostic(
            "no_avoidance",
            f"No bend in {m} mode with an obstacle on the {ex.side} (eyeL_val = {ex.left:.2f}, "
            f"eyeR_val = {ex.right:.2f}): the offset is only {ex.mean_offset:+.3f} rad{also}. "
            "spine_offset must bend the body in both modes and for both eyes.",
            measured={"offset_rad": round(ex.mean_offset, 4), "mode": m},
            expected={"min_offset_rad": minr})
    else:
        diag = None
    card.check("turns_away", not toward and not weak, diag)


def _response_curve(group: list[EyeSegment]) -> list[EyeSegment]:
    """A mode and side's segments from the farthest obstacle to the nearest, leaving out
    those whose offset the joint limits hide (see :attr:`EyeSegment.pinned`)."""
    return [s for s in sorted(group, key=lambda s: s.nearness) if not s.pinned]


def on_off(curve: list[EyeSegment], minr: float, growth: float, ratio: float) -> bool:
    """Whether a response curve (far to near, unpinned) is an on/off law: two or more
    distances answered with the same bend (within ``growth`` and ``ratio``), and every
    distance not answered farther than every one answered (an if with a threshold). A
    law whose nearer bends the limits pin is not: those are left out of the curve."""
    mags = [abs(s.mean_offset) for s in curve]
    answered = [k for k, m in enumerate(mags) if m >= minr]
    if len(answered) < 2:
        return False
    silent = [k for k, m in enumerate(mags) if m < minr]
    if silent and max(silent) > min(answered):
        return False
    on = [mags[k] for k in answered]
    return max(on) - min(on) < growth and min(on) / max(on) >= ratio


def _grows_with_nearness(ctx: TaskContext, card: Scorecard, b: _Bench) -> None:
    """A nearer obstacle, a bend at least as large, over the whole response curve (every
    scripted distance); an on/off response is noted (or penalised)."""
    minr, tol = b.tol["min_response_rad"], b.tol
    shrinking, flat = [], []
    for (mode, side), group in sorted(b.groups.items()):
        curve = _response_curve(group)
        if len(curve) < 2:
            continue
        mags = [abs(s.mean_offset) for s in curve]
        drops = [(curve[k], curve[k + 1]) for k in range(len(curve) - 1)
                 if mags[k + 1] + 1e-3 < mags[k]]
        if drops:
            far, near = drops[0]
            shrinking.append((mode, side, min(far.left, far.right), abs(far.mean_offset),
                              min(near.left, near.right), abs(near.mean_offset)))
        elif on_off(curve, minr, tol["growth_min_rad"], tol["bang_bang_ratio"]):
            flat.append((mode, side, [(round(min(s.left, s.right), 3),
                                       round(abs(s.mean_offset), 3)) for s in curve]))
    card.check("grows_with_nearness", not shrinking, Diagnostic(
        "offset_not_growing",
        "The bend is weaker when the obstacle is nearer: "
        + "; ".join(f"{m} mode, obstacle {sd}: {fo:.3f} rad at {fd:.2f} m, {no:.3f} rad at "
                    f"{nd:.2f} m" for m, sd, fd, fo, nd, no in shrinking)
        + ". Eye readings are distances (smaller = nearer).",
        measured={"cases": [list(x) for x in shrinking]}))
    if flat:
        penalty = ctx.config.option("bang_bang_penalty")
        card.penalty += penalty
        card.add(Diagnostic(
            "bang_bang_avoidance",
            "The bend does not depend on how near the obstacle is ("
            + "; ".join(f"{m} mode, obstacle {sd}: "
                        + ", ".join(f"{o:.3f} rad at {d:.2f} m" for d, o in pts)
                        for m, sd, pts in flat)
            + "): an on/off (if-based) response. The handout's hint: no if statements, make "
            "spine_offset a difference of the eye readings."
            + (f" {penalty:g} points off." if penalty else " Advisory: no points off."),
            severity="error" if penalty else "info",
            measured={"curves": [{"mode": m, "side": sd, "distance_offset": pts}
                                 for m, sd, pts in flat]}))


def _all_joints(card: Scorecard, b: _Bench) -> None:
    """The offset on every body joint, judged on the weakest response per mode and side:
    the least clipped by the joint limits."""
    tol = b.tol
    partial_joints: set[int] = set()
    weakest: dict[tuple[str, str], EyeSegment] = {}
    for m, s in b.responding:
        key = (m, s.side)
        if key not in weakest or abs(s.mean_offset) < abs(weakest[key].mean_offset):
            weakest[key] = s
    for s in weakest.values():
        mags = np.abs(s.offsets)
        top = float(np.nanmax(mags))
        for j in np.nonzero(s.measured)[0]:
            if mags[j] < tol["joint_ratio_min"] * top or np.sign(s.offsets[j]) != np.sign(
                    s.mean_offset):
                partial_joints.add(int(j))
    missing = [MOTOR_NAMES[j] for j in sorted(partial_joints)]
    card.check("all_joints", not partial_joints, Diagnostic(
        "offset_not_on_all_joints",
        f"spine_offset does not reach {', '.join(missing)}: add it to every body target "
        "target_angle[i], i = 0..5, in both the swimming and the walking expressions.",
        measured={"joints_without_offset": missing}))


def _cannot_judge(ctx: TaskContext, card: Scorecard, b: _Bench) -> TaskResult | None:
    """The whole task failed when the bench shows no avoidance to judge, else None."""
    bench = [r for r in ctx.runs.values() if r.scenario.is_bench and r.recording is not None
             and r.recording.n]
    no_motion = ctx.assignment.grading.no_motion_rad
    if bench and all(float(np.max(np.std(r.recording.commanded[:, :6], axis=0))) < no_motion
                     for r in bench):
        return card.fail_all(Diagnostic(
            "no_motion", "The body joints never move on the bench, whatever the eyes read: "
            "write the body expressions with + spine_offset, and compute spine_offset from "
            "eyeL_val and eyeR_val."))
    for run in bench:
        if ctx.eyes_clear(run):
            cmd = run.recording.commanded[run.window(ctx.settle_s)]
            pinned = card.pinned(cmd, BODY)
            if pinned:  # the baseline every offset is measured against is the limit
                return card.fail_all(card.pinned_finding(run.name, cmd, pinned))
    if not b.sided:
        return card.fail_all(Diagnostic(
            "no_avoidance", "No bench run showed an obstacle to the eyes; this scenario set "
            "cannot judge avoidance."))
    minr = b.tol["min_response_rad"]
    if not b.responding:
        worst = max(b.sided, key=lambda ms: ms[1].nearness)[1]
        return card.fail_all(Diagnostic(
            "no_avoidance",
            f"The body does not bend for obstacles: with eyeL_val = {worst.left:.2f} and "
            f"eyeR_val = {worst.right:.2f} the offset is {worst.mean_offset:+.3f} rad. Compute "
            "spine_offset from eyeL_val and eyeR_val and add it to every body target.",
            measured={"offset_rad": round(worst.mean_offset, 4)},
            expected={"min_offset_rad": minr}))
    return None


def grade(ctx: TaskContext) -> TaskResult:
    card = Scorecard(ctx, DESCRIPTION)
    tol = ctx.config.tolerances
    segs: list[tuple[str, EyeSegment]] = []
    for run in ctx.runs.values():
        if run.scenario.is_bench and run.recording is not None and run.recording.n:
            segs.extend(_segments(ctx, run))
            if not ctx.eyes_clear(run):
                card.figures.append(_eye_figure(run))
    card.metrics["bench_segments"] = [
        {"mode": m, "eyeL_val": s.left, "eyeR_val": s.right,
         "offset_rad": round(s.mean_offset, 4),
         "joint_offsets_rad": [None if np.isnan(v) else round(float(v), 4) for v in s.offsets],
         "measured_against": s.method} for m, s in segs]
    sided = [(m, s) for m, s in segs if s.side != "none"]
    groups: dict[tuple[str, str], list[EyeSegment]] = {}
    for m, s in sided:
        groups.setdefault((m, s.side), []).append(s)
    b = _Bench(clear=[(m, s) for m, s in segs if s.side == "none"], sided=sided,
               responding=[(m, s) for m, s in sided
                           if abs(s.mean_offset) >= tol["min_response_rad"]],
               groups=groups, tol=tol)
    failed = _cannot_judge(ctx, card, b)
    if failed is not None:
        _world_runs(ctx, card, judge=False)
        return failed
    _zero_when_clear(ctx, card, b)
    _turns_away(card, b)
    _grows_with_nearness(ctx, card, b)
    _all_joints(card, b)
    _world_runs(ctx, card)
    return card.result()


#: the bench parts whose mistakes decide where the robot goes in a walled world
BENCH_PARTS = ("zero_when_clear", "turns_away", "grows_with_nearness", "all_joints")
#: an eye reading this much below the open-space reading sees something (m)
IN_SIGHT_MARGIN_M = 0.01
#: steps the eyes must see something for the robot to have come within sight of a wall
IN_SIGHT_STEPS = 3


def _world_runs(ctx: TaskContext, card: Scorecard, judge: bool = True) -> None:
    """Closed loop in walled worlds: the robot comes within sight of a wall and never
    touches one.

    Swimming worlds (the head below the water for most of the run) count for
    ``world_avoids_walls``; walking worlds for
    ``walking_avoids_walls``, of weight 0 by default (advisory): with the handout's
    walking body the walk is chaotic, so whether it meets the wall is chance. Each is
    judged on its own outcome when the run reached the situation it tests (the eyes
    read a wall nearer than open space); a run that never did is "not shown", and a
    failure that follows from a bench part or a prerequisite that failed is charged
    there, its finding naming it. ``judge`` False: figures and metrics only (the bench
    already failed every part).
    """
    tol = ctx.config.tolerances
    open_reading = ctx.open_eye_reading()
    for world in ctx.world_runs():
        rec = world.recording
        if rec is None or rec.n == 0:
            continue
        # a walking or a swimming world by where the robot is (its head above or below the
        # water), not by the mode: a controller that thrashes afloat still swims there
        level = ctx.assignment.constants.WATER_LEVEL
        w = world.window(ctx.settle_s)
        walking = median(rec.gps[w, 2]) >= level
        component = "walking_avoids_walls" if walking else "world_avoids_walls"
        why = (" Walking with the handout's C-shaped body is chaotic: where the robot gets "
               "to in a walking world is partly chance, so the avoidance law in walk mode "
               "is judged on the stand (bench_walk_eyes)." if walking else "")
        contacts = int(np.sum(rec.wall_contacts > 0))
        dist = float(np.linalg.norm(rec.base_pos[-1, :2] - rec.base_pos[0, :2]))
        nearest = float(np.min(rec.eyes[w])) if len(rec.eyes[w]) else open_reading
        in_sight = int(np.sum(np.min(rec.eyes[w], axis=1) < open_reading - IN_SIGHT_MARGIN_M))
        card.metrics[f"{world.name}_wall_contact_steps"] = contacts
        card.metrics[f"{world.name}_distance_m"] = round(dist, 3)
        card.metrics[f"{world.name}_steps_wall_in_sight"] = in_sight
        fig = path_figure(world)
        if fig is not None:
            card.figures.append(fig)
        if not judge:
            continue
        tasks = () if walking else ("swim_body_wave",)
        flips = ctx.mode_flips(world)
        if flips and contacts > tol["max_wall_contacts"]:
            card.metrics[f"{world.name}_command_mode_switches"] = flips
            card.not_judged(component, (
                f"In {world.name} your commands switch between walking and swimming {flips} "
                "times: where the robot goes there shows the mode switch, which "
                "amphibious_course judges, not the avoidance law."), 0.0)
            continue
        if contacts == 0 and in_sight < IN_SIGHT_STEPS:
            speed = world.summary.get("forward_speed_bl_s")
            went = (f"{'swam' if not walking else 'walked'} {dist:.2f} m"
                    + (f" ({float(speed):+.2f} body lengths/s along its heading)"
                       if speed is not None else ""))
            card.not_shown(component, (
                f"in {world.name} the robot {went} and never came within sight of a wall "
                f"(the eyes read at least {nearest:.2f} m all the run; open space reads "
                f"{open_reading:.2f}), so avoiding the walls was not shown.{why}"),
                tasks, BENCH_PARTS)
            continue
        if contacts > tol["max_wall_contacts"]:
            k = int(np.argmax(rec.wall_contacts > 0))
            card.judge(component, False, Diagnostic(
                "wall_contact",
                f"In {world.name} the robot touched a wall at t = {rec.t[k]:.1f} s "
                f"({contacts} control steps in contact); eyes then read eyeL_val = "
                f"{rec.eyes[max(k - 1, 0), 0]:.2f}, eyeR_val = {rec.eyes[max(k - 1, 0), 1]:.2f}."
                + why,
                measured={"wall_contact_steps": contacts, "first_contact_s": float(rec.t[k])},
                expected={"max_wall_contact_steps": tol["max_wall_contacts"]}),
                tasks, BENCH_PARTS)
        else:
            card.check(component, True)


DEFINITION = TaskDefinition(SPEC, DESCRIPTION, grade, codes=(
    "no_avoidance",
    "offset_without_obstacle",
    "turns_toward_obstacle",
    "offset_not_growing",
    "bang_bang_avoidance",
    "offset_not_on_all_joints",
    "wall_contact",
))
