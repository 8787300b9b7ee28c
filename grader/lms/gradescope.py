"""Gradescope: "Export Submissions" in (it imports its grades from its own autograder).

The export holds ``submission_metadata.yml`` and one ``submission_<id>/`` folder per
submission. The metadata maps each folder to its submitters (Ruby's symbols as keys:
``:submitters:`` with ``:name:``, ``:sid:``, ``:email:``), which become the student: a
group submission lists every member, names and ids joined by ``; ``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from grader.batch.discovery import DiscoveryError, Submission, folder_submission
from grader.lms.base import ImportContext, Student, nfc
from grader.lms.files import entries

METADATA = "submission_metadata.yml"


class _Loader(yaml.SafeLoader):
    """YAML as Ruby writes it: a tagged value (``!ruby/object:...``) is read as the plain
    map, list or string it holds, never constructed."""


def _untagged(loader: yaml.SafeLoader, _suffix: str, node: yaml.Node) -> Any:
    if isinstance(node, yaml.MappingNode):
        return loader.construct_mapping(node, deep=True)
    if isinstance(node, yaml.SequenceNode):
        return loader.construct_sequence(node, deep=True)
    return loader.construct_scalar(node)  # type: ignore[arg-type]


_Loader.add_multi_constructor("!", _untagged)


def _get(data: Any, key: str) -> Any:
    """``data[":key"]`` as Ruby writes it, or ``data["key"]``."""
    if not isinstance(data, dict):
        return None
    return data.get(f":{key}", data.get(key))


class GradescopeFormat:
    """Gradescope's programming assignments."""

    name = "gradescope"
    title = "Gradescope"

    def recognises(self, folder: Path) -> bool:
        return (folder / METADATA).is_file()

    def submissions(self, folder: Path, unpack_dir: Path) -> list[Submission]:
        try:
            text = (folder / METADATA).read_text(encoding="utf-8")
            metadata = yaml.load(text, Loader=_Loader) or {}  # a SafeLoader: see _Loader
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
            raise DiscoveryError(f"{folder / METADATA} cannot be read: {exc}") from None
        if not isinstance(metadata, dict):
            raise DiscoveryError(f"{folder / METADATA}: not a map of submissions")
        subs = []
        for entry in entries(folder):
            if not entry.is_dir():
                continue
            people = [p for p in (_get(metadata.get(entry.name), "submitters") or [])
                      if isinstance(p, dict)]

            def joined(key: str, people: list[dict[str, Any]] = people) -> str:
                return "; ".join(nfc(str(_get(p, key) or "")) for p in people
                                 if _get(p, key) is not None)

            student = Student(self.name, name=joined("name"), id=joined("sid"),
                              email=joined("email"), submission_id=entry.name)
            sub = folder_submission(entry, unpack_dir / entry.name)
            sub.student = student
            if sub.controller and not sub.origin:
                sub.origin = f"{entry.name}/{sub.controller}"
            if not people:
                sub.skipped.append(f"{entry.name}: not in {METADATA}, no student known")
            subs.append(sub)
        return subs

    def write_imports(self, rows: list[dict[str, Any]], out: Path,
                      context: ImportContext) -> list[Path]:
        return []  # Gradescope takes its grades from the autograder's results.json
