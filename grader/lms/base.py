"""Who a submission belongs to, and the interface of an LMS format.

An LMS format reads the folder an LMS's "download all submissions" gives (already
unzipped) into :class:`~grader.batch.discovery.Submission` objects that carry their
:class:`Student`, and writes beside ``grades.csv`` the files that LMS imports back
(a gradebook import, feedback files). A format that has no import writes nothing.
"""

from __future__ import annotations

import unicodedata
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from grader.batch.discovery import Submission


def nfc(text: str) -> str:
    """``text`` in Unicode's composed form: a zip made on macOS spells ``ó`` as ``o`` and
    a combining accent, which must be the same name as the ``ó`` an LMS's CSV holds."""
    return unicodedata.normalize("NFC", text)


@dataclass(frozen=True)
class Student:
    """A student as the LMS knows them; every field as the LMS wrote it ("" unknown)."""

    #: the LMS the submission came from: a key of grader.lms.registry.LMS_FORMATS
    lms: str
    #: the full name, in Unicode as written ("Łukasz Żółw")
    name: str = ""
    #: the LMS's own id of the student (Moodle's participant id, Canvas's user id,
    #: Gradescope's SID)
    id: str = ""
    email: str = ""
    #: Canvas's login as its file names spell it; Gradescope's submission id
    login: str = ""
    #: Canvas's submission id, Gradescope's submission folder
    submission_id: str = ""
    #: the submission was late (Canvas's ``_LATE_``)
    late: bool = False

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any] | None) -> Student | None:
        if not data:
            return None
        known = {k: v for k, v in data.items() if k in cls.__dataclass_fields__}
        return cls(**known)


@dataclass(frozen=True)
class ImportContext:
    """What an LMS import file needs beyond the gradebook rows."""

    #: the assignment's name in the LMS (Canvas matches its gradebook column by it)
    assignment: str
    #: when the grades were made, ISO 8601 UTC (Moodle skips a row older than its grade)
    graded_at: str


class LmsFormat(Protocol):
    """One LMS: how its export is recognised and read, and what it imports back."""

    #: short name: the ``lms`` of its students, the prefix of the files it writes
    name: str
    #: how a TA calls it ("Moodle")
    title: str

    def recognises(self, folder: Path) -> bool:
        """Whether ``folder`` (an unzipped export) is laid out as this LMS writes it."""
        ...

    def submissions(self, folder: Path, unpack_dir: Path) -> list[Submission]:
        """The submissions of the export in ``folder``, each with its ``student``; files
        that need renaming or unpacking are copied under ``unpack_dir``."""
        ...

    def write_imports(self, rows: list[dict[str, Any]], out: Path,
                      context: ImportContext) -> list[Path]:
        """Write into ``out`` what this LMS imports back for the rows whose student came
        from it; the files written (none when no row did or it imports nothing)."""
        ...
