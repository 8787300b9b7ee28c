"""How long the report writers take for one submission (synthetic data, no physics).

    /tmp/venv/bin/python benchmarks/bench_reports.py [--figures 10] [--repeat 3]

Renders a full HTML report with ``--figures`` plots (six-panel body-wave plots, an
eye/offset plot and a top-down path), plus the JSON, JUnit and Gradescope outputs,
and prints the median wall and CPU time of each. The HTML dominates; its cost is the
matplotlib rendering, roughly linear in the number of panels.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "reports"))

from sample_reports import body_wave_figure, eyes_figure, graded_report, path_figure

from grader.reports.console import render_console
from grader.reports.gradescope import gradescope_results, write_results
from grader.reports.html_report import write_html_report
from grader.reports.json_report import write_json_report
from grader.reports.junit import write_junit
from grader.reports.plots import render_png


def measure(fn: Callable[[], object], repeat: int) -> tuple[float, float]:
    walls, cpus = [], []
    for _ in range(repeat):
        w, c = time.perf_counter(), time.process_time()
        fn()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return statistics.median(walls), statistics.median(cpus)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figures", type=int, default=10)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    report = graded_report(n_figures=args.figures)
    n_figures = sum(len(t.figures) for t in report.tasks)
    out = Path(tempfile.mkdtemp(prefix="bench_reports_"))
    render_png(path_figure())  # warm up matplotlib (font cache, imports)

    rows = [
        ("plot: 6-panel timeseries", lambda: render_png(body_wave_figure())),
        ("plot: 2-panel timeseries", lambda: render_png(eyes_figure())),
        ("plot: top-down path", lambda: render_png(path_figure())),
        (f"HTML report, {n_figures} figures", lambda: write_html_report(report, out / "r.html")),
        ("JSON", lambda: write_json_report(report, out / "r.json")),
        ("JUnit XML", lambda: write_junit(report, out / "junit.xml")),
        (
            "Gradescope results.json",
            lambda: write_results(gradescope_results(report), out / "results.json"),
        ),
        ("console table", lambda: render_console(report, width=100)),
    ]
    print(f"{'what':<32} {'wall (s)':>9} {'CPU (s)':>9}   (median of {args.repeat})")
    for name, fn in rows:
        wall, cpu = measure(fn, args.repeat)
        print(f"{name:<32} {wall:>9.3f} {cpu:>9.3f}")
    size = (out / "r.html").stat().st_size
    print(f"HTML size: {size / 1e6:.2f} MB ({out / 'r.html'})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
