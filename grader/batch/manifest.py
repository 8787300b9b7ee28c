"""``OUT/batch.json``: what a batch output folder holds, so that ``merge`` can join the
outputs of the shards of one class (and refuse those of different classes or graders).

It names the whole class (every submission, in gradebook order), the shard this folder
graded, the tasks, the scenario set (its path and the sha256 of its files) and the grader.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from grader.reports.atomic import write_text_atomic

MANIFEST = "batch.json"


@dataclass
class Manifest:
    """One batch output folder's account of itself."""

    #: every submission of the class, in gradebook order (not only this shard's)
    submissions: list[str]
    task_ids: list[str]
    scenarios: str
    scenarios_digest: str
    grader: str
    #: [K, N] of --shard K/N, or None for the whole class
    shard: list[int] | None = None
    #: the LMS assignment name the imports were written with
    assignment: str = ""
    #: submissions this folder holds a record of
    graded: list[str] = field(default_factory=list)

    def write(self, out: Path) -> Path:
        return write_text_atomic(out / MANIFEST, json.dumps(asdict(self), indent=1) + "\n")

    @classmethod
    def read(cls, out: Path) -> Manifest:
        """The manifest of ``out``; ValueError saying why it cannot be read."""
        path = out / MANIFEST
        try:
            data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
            return cls(**{k: v for k, v in data.items() if k in cls.__dataclass_fields__})
        except FileNotFoundError:
            raise ValueError(f"{out} is not the output of a batch (no {MANIFEST})") from None
        except (OSError, ValueError, TypeError) as exc:
            raise ValueError(f"{path} cannot be read: {exc}") from None
