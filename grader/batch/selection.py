"""Which of a class's submissions a batch grades: a shard of it (``--shard K/N``), or
named students (``--student``), and the plan ``--dry-run`` prints.

A shard is chosen by a hash of the submission's name, not by its place in the class:
the same student is in the same shard on every machine and every rerun, and a student
who joins late moves nobody else to another shard (which would lose their resume).
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass

from grader.batch.discovery import Submission
from grader.lms.base import nfc

_SHARD = re.compile(r"^\s*(\d+)\s*/\s*(\d+)\s*$")


@dataclass(frozen=True)
class Shard:
    """The ``index``-th (1-based) of ``count`` slices."""

    index: int
    count: int

    def __str__(self) -> str:
        return f"{self.index}/{self.count}"

    def holds(self, name: str) -> bool:
        return shard_of(name, self.count) == self.index


def parse_shard(text: str) -> Shard:
    """``"2/5"`` -> Shard(2, 5); ValueError saying what is wrong otherwise."""
    m = _SHARD.match(text)
    if m is None:
        raise ValueError(f"--shard must be K/N (e.g. 2/5: the second of five), not {text!r}")
    index, count = int(m[1]), int(m[2])
    if count < 1 or not 1 <= index <= count:
        raise ValueError(f"--shard {text}: K must be between 1 and N, and N at least 1")
    return Shard(index, count)


def shard_of(name: str, count: int) -> int:
    """The shard (1..count) a submission named ``name`` belongs to."""
    digest = hashlib.sha256(name.encode("utf-8")).digest()
    return int.from_bytes(digest[:8], "big") % count + 1


def matches(sub: Submission, wanted: str) -> bool:
    """Whether ``wanted`` names ``sub``: its submission name, the student's id, name or
    login (case and accents as written), or the file or folder it came from."""
    w = nfc(wanted.strip()).casefold()
    names = {sub.name, sub.source.name, sub.origin}
    if sub.student is not None:
        names |= {sub.student.id, sub.student.name, sub.student.login, sub.student.email}
    return any(n and nfc(n).casefold() == w for n in names)


def pick_students(subs: list[Submission], wanted: list[str]) -> list[Submission]:
    """The submissions named in ``wanted``; ValueError naming any that matches none."""
    missing = [w for w in wanted if not any(matches(s, w) for s in subs)]
    if missing:
        known = ", ".join(s.name for s in subs[:8]) + (", ..." if len(subs) > 8 else "")
        raise ValueError(f"--student {', '.join(missing)}: no such submission "
                         f"(submissions are {known})")
    return [s for s in subs if any(matches(s, w) for w in wanted)]


def plan_lines(subs: list[Submission], graded: set[str]) -> list[str]:
    """What ``--dry-run`` prints: per submission, its student and the file chosen."""
    lines = []
    for sub in subs:
        who = ""
        if sub.student is not None and (sub.student.name or sub.student.id):
            who = f" ({sub.student.name}{', id ' + sub.student.id if sub.student.id else ''}"
            who += ", late)" if sub.student.late else ")"
        action = "already graded" if sub.name in graded else "to grade"
        if sub.problem:
            lines.append(f"{sub.name}{who}: no controller: {sub.problem}")
        else:
            lines.append(f"{sub.name}{who}: {sub.chosen} [{action}]")
        lines += [f"    skipped {s}" for s in sub.skipped]
    return lines
