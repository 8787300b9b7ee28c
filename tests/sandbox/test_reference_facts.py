"""The world's physics facts, shown by the reference solution through `salamander-grader run`.

tests/world/test_physics_facts.py states the facts for the handout's formulas driven
in-process; here the same facts come from the reference file itself, run as a student's
file is (its own process, the Webots-compatible API, the graded scenarios), and from
the reference with one line changed where a fact needs a different controller.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from grader import cli

REFERENCE = Path(__file__).resolve().parents[2] / "reference" / "salamander_reference.py"
OFFSET_LINE = "    spine_offset = eyeR_val - eyeL_val"
PHASE_LINE = "    phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0"


def controller(tmp_path: Path, old: str | None = None, new: str | None = None) -> Path:
    """The reference, or the reference with the one line ``old`` replaced by ``new``."""
    text = REFERENCE.read_text()
    if old is not None:
        assert text.count(old) == 1, old
        text = text.replace(old, new or "")
    path = tmp_path / f"controller_{len(list(tmp_path.glob('controller_*.py')))}.py"
    path.write_text(text)
    return path


def run(path: Path, scenario: str, tmp_path: Path) -> dict:
    out = tmp_path / f"{path.stem}_{scenario}.json"
    assert cli.main(["run", str(path), "--scenario", scenario, "--json", str(out)]) == 0
    summary = json.loads(out.read_text())
    assert summary["controller_status"] == "ok", summary["controller_message"]
    return summary


def test_it_swims_forward_afloat_in_swim_mode(tmp_path: Path) -> None:
    summary = run(controller(tmp_path), "swim_open_water", tmp_path)
    assert summary["forward_speed_bl_s"] >= 0.18
    assert summary["mode_time_s"]["walk"] == 0.0
    assert summary["final_position"][2] > -0.06  # afloat


def test_a_phase_that_increases_swims_backward(tmp_path: Path) -> None:
    path = controller(tmp_path, PHASE_LINE, PHASE_LINE.replace("-=", "+="))
    assert run(path, "swim_open_water", tmp_path)["forward_speed_bl_s"] < -0.1


@pytest.mark.parametrize(("offset", "sign"), [("0.1", -1), ("-0.1", +1)])
def test_a_spine_offset_turns_it_clockwise_when_positive(tmp_path: Path, offset: str,
                                                          sign: int) -> None:
    path = controller(tmp_path, OFFSET_LINE, f"    spine_offset = {offset}")
    assert sign * run(path, "swim_open_water", tmp_path)["yaw_rate_deg_s"] > 5.0


def test_its_eyes_keep_it_off_the_wall_and_blind_it_hits_it(tmp_path: Path) -> None:
    assert run(controller(tmp_path), "swim_wall", tmp_path)["wall_contacts"] == 0
    blind = controller(tmp_path, OFFSET_LINE, "    spine_offset = 0.0")
    assert run(blind, "swim_wall", tmp_path)["wall_contacts"] > 0


def test_its_legs_walk_it_forward_on_land(tmp_path: Path) -> None:
    summary = run(controller(tmp_path), "walk_flat", tmp_path)  # body held, legs alone
    assert summary["forward_speed_bl_s"] >= 0.1
    assert summary["mode_time_s"]["swim"] == 0.0


def test_in_the_webots_world_it_walks_into_the_pool_and_stands_in_the_shallows(
        tmp_path: Path) -> None:
    """The handout's swimming legs, phase - fmod(phase, 2*pi), are held at 0, which in
    Webots' leg frame points them down: in the shallows past the shore the robot stands
    on them, its head rises above WATER_LEVEL - 0.003 and the GPS rule switches it back
    to walking (docs/grading.md, amphibious_course; the sample's -pi/2 parking, which
    swims off, is tests/world/test_physics_facts.py's). It walks down the slope, reaches
    the water and switches to swimming there, past the shore, touching no wall."""
    summary = run(controller(tmp_path), "webots_world", tmp_path)
    assert summary["mode_time_s"]["walk"] > 1.0 and summary["mode_time_s"]["swim"] > 1.0
    assert 0.0 < summary["final_position"][1] < 1.0  # past the shore (y = 0), in the shallows
    assert summary["wall_contacts"] == 0


def test_from_the_samples_own_start_it_walks_on_the_plateau(tmp_path: Path) -> None:
    """`run --world webots_world`: the sample's start on the plateau, body free, as in
    Webots. Where a walk from there ends depends on small differences (docs/world.md
    gives its spread), so only what holds for any such input is asserted here: the run
    ends normally, it walks on land, and it gets somewhere."""
    out = tmp_path / "wbt.json"
    assert cli.main(["run", str(REFERENCE), "--world", "webots_world", "--duration", "60",
                     "--json", str(out)]) == 0
    summary = json.loads(out.read_text())
    assert summary["controller_status"] == "ok"
    assert summary["mode_time_s"]["walk"] > 5.0
    assert summary["distance_m"] > 1.0
