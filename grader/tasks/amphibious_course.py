"""Task amphibious_course: the Webots sample world from start to swimming.

The robot starts on land facing the slope; it must walk down to the water (the GPS rule
puts it in swim mode), switch to swimming (its commands become a travelling wave) and
swim on without touching the islands or the walls.
"""

from __future__ import annotations

import math

import numpy as np

from grader.analysis.waveform import fit_body
from grader.tasks.context import TaskContext
from grader.tasks.figures import path_figure
from grader.tasks.result import Diagnostic, TaskResult
from grader.tasks.scoring import Scorecard, ending_result
from grader.world.recording import SWIM

DESCRIPTION = (
    "In webots_world (the sample's arena) the robot must walk down the slope to the water "
    "within the time limit, switch to swimming there (a travelling body wave), swim on, and "
    "never touch the islands or the walls."
)


def grade(ctx: TaskContext) -> TaskResult:
    ended = ending_result(ctx, DESCRIPTION)
    if ended is not None:
        return ended
    card = Scorecard(ctx, DESCRIPTION)
    tol = ctx.config.tolerances
    worlds = [r for r in ctx.world_runs() if r.recording is not None and r.recording.n]
    if not worlds:
        card.fail_all(Diagnostic("no_motion", "No world run to judge the course on."))
        return card.result()
    run = worlds[0]
    rec = run.recording
    assert rec is not None
    card.metrics["scenario"] = run.name
    swim = rec.mode == SWIM
    dist_total = float(np.linalg.norm(rec.base_pos[-1, :2] - rec.base_pos[0, :2]))
    card.metrics["displacement_m"] = round(dist_total, 3)
    if not swim.any() or float(rec.t[int(np.argmax(swim))]) > tol["reach_water_within_s"]:
        where = rec.base_pos[-1]
        card.check("reached_water", False, Diagnostic(
            "never_reached_water" if dist_total >= 0.1 else "no_motion",
            f"The robot did not reach the water within {tol['reach_water_within_s']:g} s: it "
            f"ended at x = {where[0]:.2f}, y = {where[1]:.2f} m, elevation {rec.gps[-1, 2]:+.3f} m "
            f"{dist_total:.2f} m from its start. Walking must carry it down the slope.",
            measured={"final_position": np.round(where, 3).tolist(),
                      "displacement_m": round(dist_total, 3)},
            expected={"reach_water_within_s": tol["reach_water_within_s"]}))
        for name in ("mode_transition", "swims_on", "avoids_walls"):
            card.check(name, False)
        fig = path_figure(run)
        if fig is not None:
            card.figures.append(fig)
        return card.result()
    k = int(np.argmax(swim))
    t_water = float(rec.t[k])
    card.metrics["reached_water_s"] = round(t_water, 3)
    card.check("reached_water", True)

    # switched: commands after the switch form a travelling wave
    after = slice(min(k + int(1.0 / rec.control_step_s), rec.n - 1), rec.n)
    t_after = rec.t[after]
    ok_switch = False
    lag_deg = 0.0
    if len(t_after) > 16:
        wave = fit_body(t_after, rec.commanded[after, :6])
        lag_deg = math.degrees(abs(wave.mean_lag))
        ok_switch = lag_deg >= 20 and float(wave.amplitudes.mean()) > 0.05
    card.metrics["lag_after_switch_deg"] = round(lag_deg, 1)
    card.check("mode_transition", ok_switch, Diagnostic(
        "no_mode_transition",
        f"The GPS elevation fell below WATER_LEVEL at t = {t_water:.1f} s but the body commands "
        f"afterwards are not a swimming wave (neighbour lag {lag_deg:.0f} deg): check the mode "
        "switch (SWIM when the elevation is below WATER_LEVEL - 0.015).",
        measured={"lag_deg": round(lag_deg, 1)}))

    swim_time = float(np.sum(swim)) * rec.control_step_s
    swim_dist = float(np.linalg.norm(rec.base_pos[-1, :2] - rec.base_pos[k, :2]))
    card.metrics["swim_time_s"] = round(swim_time, 3)
    card.metrics["swim_distance_m"] = round(swim_dist, 3)
    card.check("swims_on", swim_time >= tol["min_swim_s"] and swim_dist >= tol[
        "min_swim_distance_m"], Diagnostic(
        "slow_swim",
        f"After reaching the water the robot swam {swim_dist:.2f} m in {swim_time:.1f} s of "
        f"swim mode; expected at least {tol['min_swim_distance_m']:g} m in "
        f"{tol['min_swim_s']:g} s.",
        measured={"swim_distance_m": round(swim_dist, 3), "swim_time_s": round(swim_time, 2)},
        expected={"min_swim_distance_m": tol["min_swim_distance_m"],
                  "min_swim_s": tol["min_swim_s"]}))
    contacts = int(np.sum(rec.wall_contacts > 0))
    card.metrics["wall_contact_steps"] = contacts
    first = float(rec.t[int(np.argmax(rec.wall_contacts > 0))]) if contacts else None
    card.check("avoids_walls", contacts <= tol["max_wall_contacts"], Diagnostic(
        "wall_contact",
        f"The robot touched an island or a wall ({contacts} control steps, first at "
        f"t = {first if first is None else round(first, 1)} s).",
        measured={"wall_contact_steps": contacts},
        expected={"max_wall_contact_steps": tol["max_wall_contacts"]}))
    fig = path_figure(run)
    if fig is not None:
        card.figures.append(fig)
    return card.result()
