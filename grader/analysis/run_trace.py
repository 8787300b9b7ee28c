"""A run's trace as CSV, one row per control step, for people's own tools.

``salamander-grader run ... --trace FILE.csv`` writes it, so that an instructor can plot
a run or set it beside a trace recorded in Webots (docs/traces.md describes the columns).
Every value is the recording's own, written so that it reads back as the same float
(Python's shortest round-trip form); nothing is resampled: the time column is the
recording's ``t``, the simulated time at the end of each control step.
"""

from __future__ import annotations

import csv
import io

from grader.analysis.locomotion import headings
from grader.world.recording import MODE_NAMES, MOTOR_NAMES, N_MOTORS, Recording

#: the columns, in order: time, mode, GPS, eyes, the ten targets, the ten angles, heading
TRACE_COLUMNS: tuple[str, ...] = (
    "t", "mode", "gps_x", "gps_y", "gps_z", "ds_left", "ds_right",
    *(f"target_{i}" for i in range(N_MOTORS)),
    *(f"angle_{name}" for name in MOTOR_NAMES),
    "heading",
)


def trace_csv(rec: Recording) -> str:
    """The CSV text of ``rec``'s filled rows (a header line, then one line per row)."""
    n = rec.n
    heading = headings(rec)[:n].tolist() if n else []
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(TRACE_COLUMNS)
    t, gps, eyes = rec.t[:n].tolist(), rec.gps[:n].tolist(), rec.eyes[:n].tolist()
    targets, angles = rec.commanded[:n].tolist(), rec.measured[:n].tolist()
    modes = [MODE_NAMES[int(m)] for m in rec.mode[:n]]
    for k in range(n):
        writer.writerow([t[k], modes[k], *gps[k], *eyes[k], *targets[k], *angles[k],
                         heading[k]])
    return out.getvalue()
