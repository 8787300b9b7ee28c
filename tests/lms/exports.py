"""Sample exports laid out as each LMS writes them, one factory per registered format.

Each class has a student whose name is not ASCII (``Łukasz Żółw``), one who submitted a
controller, and each LMS's own oddities: Moodle's online-text folders, Canvas's ``-N``
resubmissions and ``_LATE_``, Gradescope's metadata with Ruby-symbol keys.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TEMPLATE = ROOT / "student_template" / "salamander.py"
REFERENCE = ROOT / "reference" / "salamander_reference.py"
HELPER = "def gain():\n    return 1.0\n"


def moodle(dest: Path) -> dict[str, dict[str, str]]:
    """A Moodle "Download all submissions" (folders per student and plugin)."""
    a = dest / "Łukasz Żółw_101_assignsubmission_file_"
    a.mkdir(parents=True)
    (a / "salamander.py").write_bytes(REFERENCE.read_bytes())
    (a / "helper.py").write_text(HELPER)
    t = dest / "Łukasz Żółw_101_assignsubmission_onlinetext_"
    t.mkdir()
    (t / "onlinetext.html").write_text("<p>My controller is attached.</p>")
    b = dest / "Ann Lee_102_assignsubmission_onlinetext_"  # pasted her controller
    b.mkdir()
    code = TEMPLATE.read_text().replace("&", "&amp;").replace("<", "&lt;")
    (b / "onlinetext.html").write_text(
        "<pre>" + code.replace(" ", "&nbsp;").replace("\n", "<br>") + "</pre>")
    c = dest / "Zoë Brown_103_assignsubmission_onlinetext_"  # wrote a sentence only
    c.mkdir()
    (c / "onlinetext.html").write_text("<p>I could not finish, sorry.</p>")
    return {"101": {"name": "Łukasz Żółw", "file": "salamander.py"},
            "102": {"name": "Ann Lee", "file": "onlinetext.html"},
            "103": {"name": "Zoë Brown", "file": ""}}


def canvas(dest: Path) -> dict[str, dict[str, str]]:
    """A Canvas "Download Submissions": flat, login_userid_submissionid_file."""
    dest.mkdir(parents=True)
    (dest / "zowlukasz_201_9001_salamander.py").write_text("print('first try')\n")
    (dest / "zowlukasz_201_9001_salamander-1.py").write_text("print('second try')\n")
    (dest / "zowlukasz_201_9001_salamander-2.py").write_bytes(REFERENCE.read_bytes())
    (dest / "zowlukasz_201_9001_helper.py").write_text(HELPER)
    (dest / "leeann_LATE_202_9002_salamander.py").write_bytes(TEMPLATE.read_bytes())
    return {"201": {"name": "zowlukasz", "file": "zowlukasz_201_9001_salamander-2.py"},
            "202": {"name": "leeann", "file": "leeann_LATE_202_9002_salamander.py"}}


def gradescope(dest: Path) -> dict[str, dict[str, str]]:
    """A Gradescope "Export Submissions": metadata and a folder per submission."""
    dest.mkdir(parents=True)
    for folder, source in (("submission_301", REFERENCE), ("submission_302", TEMPLATE)):
        (dest / folder).mkdir()
        (dest / folder / "salamander.py").write_bytes(source.read_bytes())
    (dest / "submission_metadata.yml").write_text(
        "submission_301:\n"
        "  :submitters:\n"
        "  - :name: Łukasz Żółw\n"
        "    :sid: 's301'\n"
        "    :email: lukasz@example.edu\n"
        "  :created_at: 2026-12-01 10:00:00.000000000 +00:00\n"
        "  :score: 0.0\n"
        "submission_302:\n"
        "  :submitters:\n"
        "  - :name: Ann Lee\n"
        "    :sid: 's302'\n"
        "    :email: ann@example.edu\n", encoding="utf-8")
    return {"s301": {"name": "Łukasz Żółw", "file": "submission_301/salamander.py"},
            "s302": {"name": "Ann Lee", "file": "submission_302/salamander.py"}}


#: a sample export for every registered format (the contract test requires one each)
EXPORTS: dict[str, Callable[[Path], dict[str, dict[str, str]]]] = {
    "moodle": moodle, "canvas": canvas, "gradescope": gradescope}
