"""`check --replays --replays-beside REFERENCE`: each world run's replay and the
reference's run of the same scenario, side by side in one animation in the report."""

from __future__ import annotations

import base64
import io
import re
from pathlib import Path

from PIL import Image

from grader.cli import main
from grader.config import default_scenarios_dir

ROOT = Path(__file__).resolve().parents[2]
TEMPLATE = ROOT / "student_template" / "salamander.py"
REFERENCE = ROOT / "reference" / "salamander_reference.py"


def _short_set(dest: Path) -> Path:
    """The swimming wave alone, with a 1 s open-water run (five frames a replay)."""
    dest.mkdir()
    bench = (default_scenarios_dir() / "bench_swim.yaml").read_text()
    feeds = "feeds: [swim_body_wave, swim_legs, obstacle_avoidance]"
    assert feeds in bench
    (dest / "bench_swim.yaml").write_text(bench.replace(feeds, "feeds: [swim_body_wave]"))
    (dest / "swim_short.yaml").write_text(
        "description: a short swim\nworld: swim_open_water\nduration_s: 1.0\n"
        "feeds: [swim_body_wave]\n")
    shipped = (default_scenarios_dir() / "assignment.yaml").read_text()
    head = shipped.split("\ntasks:", 1)[0]
    (dest / "assignment.yaml").write_text(head + "\ntasks:\n  swim_body_wave: {}\n")
    return dest


def _gifs(html: str) -> list[Image.Image]:
    return [Image.open(io.BytesIO(base64.b64decode(b64)))
            for b64 in re.findall(r'src="data:image/gif;base64,([^"]+)"', html)]


def test_the_reference_replays_beside_the_graded_run(tmp_path: Path, capsys) -> None:
    scenarios = _short_set(tmp_path / "set")
    report = tmp_path / "report"
    assert main(["check", str(TEMPLATE), "--scenarios", str(scenarios), "--quiet",
                 "--jobs", "1", "--report", str(report), "--replays",
                 "--replays-beside", str(REFERENCE)]) in (0, 1)
    (gif,) = _gifs((report / "report.html").read_text())
    assert gif.size == (640 + 8 + 640, 480) and gif.n_frames >= 5
    frame = gif.convert("RGB")
    left, right = frame.crop((0, 0, 640, 480)), frame.crop((648, 0, 1288, 480))
    assert left.tobytes() != right.tobytes()  # two runs, not one twice
    assert (report / "replays" / "swim_short.reference.gif").is_file()


def test_replays_beside_needs_replays_and_a_controller(tmp_path: Path, capsys) -> None:
    assert main(["check", str(TEMPLATE), "--replays-beside", str(REFERENCE)]) == 2
    assert "--replays-beside needs --replays" in capsys.readouterr().err
    assert main(["check", str(TEMPLATE), "--replays", "--replays-beside",
                 str(tmp_path / "nope.py")]) == 2
    assert "nope.py" in capsys.readouterr().err
