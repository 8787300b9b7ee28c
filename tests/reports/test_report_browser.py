"""The reports and a replay frame, opened in a real headless Chromium (skipped where
there is none): the page never scrolls sideways, every table fits the page or scrolls in
its own box, every plot and replay decodes, and screenshots are taken to look at.

Set SALAMANDER_SCREENSHOTS=DIR to keep the screenshots (report.png, replay.png).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from sample_reports import graded_report

from grader.reports.html_report import render_html
from grader.tasks.result import Figure, Series

CHROMIUM = next((p for p in (shutil.which(n) for n in (
    "chromium", "chromium-browser", "google-chrome", "google-chrome-stable")) if p), None)
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium on this machine")
WIDTH = 1000

#: measures the laid-out page and writes it into the DOM, which --dump-dom prints
PROBE = """<script>
addEventListener("load", () => {
  const out = {innerWidth, scrollWidth: document.documentElement.scrollWidth, tables: [],
               images: []};
  for (const t of document.querySelectorAll("table")) {
    const box = t.closest(".wide") || t;
    out.tables.push({right: box.getBoundingClientRect().right,
                     overflow: box.scrollWidth - box.clientWidth});
  }
  for (const i of document.images) {
    out.images.push({alt: i.alt, ok: i.complete && i.naturalWidth > 0,
                     width: i.naturalWidth, height: i.naturalHeight,
                     right: i.getBoundingClientRect().right});
  }
  const pre = document.createElement("pre");
  pre.id = "probe"; pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
});
</script>"""


def _chromium(*args: str, profile: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--hide-scrollbars", f"--user-data-dir={profile}", *args],
        capture_output=True, text=True, timeout=120)


def _mode_switch_figure() -> Figure:
    """Shaped as amphibious_course's mode-switch figure: three panels, own labels."""
    t = np.linspace(0, 8, 250)
    z = -0.01 - 0.01 * np.sin(t)
    return Figure(
        title="bench_mode_switch: GPS elevation and the mode switch", kind="timeseries",
        panels=[[Series("GPS elevation (scripted)", t, z, "other"),
                 Series("switch to SWIM below", t, np.full_like(t, -0.015), "reference"),
                 Series("switch to WALK above", t, np.full_like(t, -0.003), "reference")],
                [Series("mode of your commands (1 = swim)", t, (z < -0.015) * 1.0, "student"),
                 Series("expected mode", t, (z < -0.012) * 1.0, "reference")],
                [Series("target_angle[6] (yours)", t, -t, "student")]],
        panel_titles=["elevation (m)", "mode", "motor_leg_1 target (rad)"])


@pytest.fixture(scope="module")
def real_replay(tmp_path_factory) -> Path:
    """A real replay: half a second of swimming, filmed as `check --replays` films it."""
    from grader.world.replay import ReplayOptions
    from grader.world.simulation import Simulation

    path = tmp_path_factory.mktemp("replay") / "swim_open_water.gif"
    sim = Simulation("swim_open_water", duration_s=0.45,
                     replay=ReplayOptions(path, label="swim_open_water: yours"))
    sim.reset()
    k = 0
    while not sim.done:
        phase = -2 * np.pi * 1.4 * 0.032 * k
        sim.step(np.array([0.6 * np.sin(phase + 2 * np.pi * i / 5) for i in range(6)]
                          + [0.0] * 4))
        k += 1
    sim.close()
    return path


def _shots() -> Path | None:
    folder = os.environ.get("SALAMANDER_SCREENSHOTS")
    if folder:
        Path(folder).mkdir(parents=True, exist_ok=True)
    return Path(folder) if folder else None


def test_the_report_lays_out_in_a_browser(tmp_path: Path, real_replay: Path) -> None:
    report = graded_report(replay=real_replay)
    report.tasks[-1].figures.append(_mode_switch_figure())
    html = render_html(report)
    page = tmp_path / "report.html"
    page.write_text(html)
    probe = tmp_path / "probe.html"
    probe.write_text(html.replace("</body>", PROBE + "</body>"))
    dom = _chromium(f"--window-size={WIDTH},900", "--virtual-time-budget=10000",
                    "--dump-dom", probe.as_uri(), profile=tmp_path / "p1")
    found = re.search(r'<pre id="probe">(.*?)</pre>', dom.stdout, re.S)
    assert found, dom.stderr[-2000:]
    data = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    assert data["scrollWidth"] <= data["innerWidth"], "the page scrolls sideways"
    assert data["tables"] and all(t["right"] <= data["innerWidth"] + 1 for t in data["tables"])
    # and no table needs scrolling in its box: it fits the page
    assert [t for t in data["tables"] if t["overflow"] > 1] == []
    plots = [i for i in data["images"] if not i["alt"].startswith("replay")]
    (replay,) = [i for i in data["images"] if i["alt"].startswith("replay")]
    assert len(plots) >= 4 and all(i["ok"] for i in plots)
    assert replay["ok"] and (replay["width"], replay["height"]) == (640, 480)
    assert all(i["right"] <= data["innerWidth"] + 1 for i in data["images"])

    shot = tmp_path / "report.png"
    _chromium(f"--window-size={WIDTH},5000", f"--screenshot={shot}", page.as_uri(),
              profile=tmp_path / "p2")
    pixels = np.asarray(Image.open(shot).convert("RGB"))
    assert pixels.shape[1] == WIDTH and pixels.std() > 10  # a page, not a blank
    keep = _shots()
    if keep:
        shutil.copy(shot, keep / "report.png")


def test_a_replay_frame_in_the_browser(tmp_path: Path, real_replay: Path) -> None:
    import base64

    b64 = base64.b64encode(real_replay.read_bytes()).decode()
    page = tmp_path / "replay.html"
    page.write_text(f'<!DOCTYPE html><html><body style="margin:0">'
                    f'<img src="data:image/gif;base64,{b64}"></body></html>')
    shot = tmp_path / "replay.png"
    _chromium("--window-size=640,480", f"--screenshot={shot}", page.as_uri(),
              profile=tmp_path / "p3")
    frame = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert frame.shape[:2] == (480, 640)
    # the time caption (white on a dark box, top left) and the water (blue below)
    corner = frame[:40, :200]
    assert (corner.max(axis=2) > 230).any() and (corner.max(axis=2) < 40).any()
    lower = frame[300:, :]
    assert np.median(lower[..., 2] - lower[..., 0]) > 30
    keep = _shots()
    if keep:
        shutil.copy(shot, keep / "replay.png")
