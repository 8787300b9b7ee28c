"""The order in which a check hands its scenarios to the workers: the costliest first.

With two workers, a long scenario handed out last keeps one worker busy while the other
waits: the check lasts as long as that scenario's tail. Handing out the longest first
(longest-processing-time scheduling) avoids that, given a good guess of each one's
cost. Simulated seconds are a poor guess (a second of walking, with its contacts, costs
several seconds of swimming), so the guess is the wall time the same scenario took the
last time it ran on this machine, kept in a small file of the grader's user
(``$SALAMANDER_GRADER_COSTS``, else ``~/.cache/salamander-grader/scenario-seconds.json``:
mode 0600, in a folder made 0700 if it makes one; it changes the mode of no folder it
finds). Until every scenario of a check has such a time, the order is by simulated
duration.

The order changes no score: each scenario runs in a fresh world in its own process and
results are collected by name. The file holds a hash per scenario (of its name, world,
duration and fixture), never a name, so it says nothing of a hidden scenario; a file that
cannot be read or written is no error, only no guess.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from grader.config import Scenario

#: the most entries kept (a TA's many scenario sets over a term stay a few KiB)
MAX_ENTRIES = 512


def costs_path() -> Path:
    env = os.environ.get("SALAMANDER_GRADER_COSTS")
    return Path(env) if env else (
        Path.home() / ".cache" / "salamander-grader" / "scenario-seconds.json")


def scenario_key(scenario: Scenario) -> str:
    """What identifies a scenario's cost: what it runs, not its file or its name alone."""
    what = f"{scenario.name}|{scenario.world}|{scenario.duration_s!r}|{scenario.hold_body}"
    return hashlib.sha256(what.encode()).hexdigest()[:20]


def _read() -> dict[str, float]:
    try:
        data = json.loads(costs_path().read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {k: float(v) for k, v in data.items()
            if isinstance(k, str) and isinstance(v, int | float) and v >= 0}


def costliest_first(scenarios: Iterable[Scenario]) -> list[Scenario]:
    """``scenarios`` in the order to hand them out; ties by name (deterministic)."""
    scenarios = list(scenarios)
    seconds = _read()
    keys = {s.name: scenario_key(s) for s in scenarios}
    if scenarios and all(keys[s.name] in seconds for s in scenarios):
        return sorted(scenarios, key=lambda s: (-seconds[keys[s.name]], s.name))
    return sorted(scenarios, key=lambda s: (-s.duration_s, s.name))


def remember(wall_s: Iterable[tuple[Scenario, float]]) -> None:
    """Keep these scenarios' wall times for the next check's order (atomically; a
    scenario's newest time replaces its old one, the oldest entries go first)."""
    fresh = {scenario_key(s): round(float(w), 3) for s, w in wall_s
             if isinstance(w, int | float) and w >= 0}
    if not fresh:
        return
    path = costs_path()
    with contextlib.suppress(OSError):
        if not path.parent.is_dir():  # a folder of its own, private; never one it found
            path.parent.mkdir(mode=0o700, parents=True)
        merged = {**{k: v for k, v in _read().items() if k not in fresh}, **fresh}
        if len(merged) > MAX_ENTRIES:
            merged = dict(list(merged.items())[-MAX_ENTRIES:])
        fd, tmp = tempfile.mkstemp(prefix=".scenario-seconds.", dir=path.parent)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as out:
                json.dump(merged, out)
            os.replace(tmp, path)
        except OSError:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise
