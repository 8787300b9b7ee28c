"""Which files are the submissions: files, per-student folders, zips; the controller rule."""

from __future__ import annotations

import zipfile

import pytest

from grader.batch.discovery import DiscoveryError, builds_robot, discover

ROBOT = "from controller import Robot\nrobot = Robot()\n"
HELPER = "def wave(t):\n    return 0.0\n"


def test_a_folder_of_files_and_of_student_folders(tmp_path):
    cls = tmp_path / "class"
    (cls / "carol").mkdir(parents=True)
    (cls / "carol" / "helpers.py").write_text(HELPER)
    (cls / "carol" / "my_salamander.py").write_text("import helpers\n" + ROBOT)
    (cls / "carol" / "notes.txt").write_text("data the controller reads")
    (cls / "dave").mkdir()
    (cls / "dave" / "only.py").write_text(HELPER)  # one file: it is the controller
    (cls / "alice.py").write_text(ROBOT)
    (cls / ".hidden.py").write_text(ROBOT)
    (cls / "__pycache__").mkdir()
    subs = {s.name: s for s in discover(cls, tmp_path / "unpack")}
    assert sorted(subs) == ["alice", "carol", "dave"]
    assert subs["carol"].controller == "my_salamander.py"
    assert subs["carol"].files == ["helpers.py", "my_salamander.py", "notes.txt"]
    assert subs["dave"].controller == "only.py" and not subs["dave"].problem
    staged = subs["carol"].stage(tmp_path / "stage")
    assert staged.name == "my_salamander.py" and (staged.parent / "helpers.py").is_file()


def test_a_folder_without_a_single_controller_says_why(tmp_path):
    cls = tmp_path / "class"
    for name, files in {"erin": {"a.py": HELPER, "b.py": HELPER},
                        "frank": {"a.py": ROBOT, "b.py": "import controller\n"
                                                         "r = controller.Robot()\n"},
                        "grace": {"readme.txt": "no code"}}.items():
        (cls / name).mkdir(parents=True)
        for f, text in files.items():
            (cls / name / f).write_text(text)
    subs = {s.name: s for s in discover(cls, tmp_path / "unpack")}
    assert "none is a controller" in subs["erin"].problem and "a.py, b.py" in subs["erin"].problem
    assert "2 files are controllers" in subs["frank"].problem
    assert subs["grace"].problem == "no .py or .c file in this folder"


def test_a_zip_of_the_class_folder(tmp_path):
    archive = tmp_path / "class.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        zf.writestr("class/alice.py", ROBOT)
        zf.writestr("class/bob/controller.py", ROBOT)
        zf.writestr("__MACOSX/class/._alice.py", "junk")
    subs = discover(archive, tmp_path / "unpack")
    assert [(s.name, s.controller) for s in subs] == [("alice", ""), ("bob", "controller.py")]
    assert subs[0].controller_path.read_text() == ROBOT


def test_an_unsafe_zip_is_refused(tmp_path):
    archive = tmp_path / "evil.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        zf.writestr("../../outside.py", ROBOT)
    with pytest.raises(DiscoveryError, match="unsafe path"):
        discover(archive, tmp_path / "unpack")
    assert not (tmp_path.parent / "outside.py").exists()


def test_names_are_unique_and_safe(tmp_path):
    cls = tmp_path / "class"
    cls.mkdir()
    (cls / "Jo Smith.py").write_text(ROBOT)
    (cls / "Jo_Smith").mkdir()
    (cls / "Jo_Smith" / "c.py").write_text(ROBOT)
    assert sorted(s.name for s in discover(cls, tmp_path / "u")) == ["Jo_Smith", "Jo_Smith-2"]


def test_missing_or_not_a_folder(tmp_path):
    with pytest.raises(DiscoveryError, match="not found"):
        discover(tmp_path / "nope", tmp_path / "u")
    (tmp_path / "f.txt").write_text("x")
    with pytest.raises(DiscoveryError, match="neither a folder nor a zip"):
        discover(tmp_path / "f.txt", tmp_path / "u")


def test_builds_robot_reads_the_syntax_tree():
    assert builds_robot(ROBOT)
    assert not builds_robot("# Robot() in a comment\nx = 'Robot()'\n")
    assert builds_robot("robot = Robot(\n")  # a syntax error: by its text


C_CONTROLLER = "#include <webots/robot.h>\nint main() {\n  wb_robot_init();\n  return 0;\n}\n"
C_HELPER = ("/* wb_robot_init() is called by the controller, not here */\n"
            "double twice(double x) {\n  return 2 * x;\n}\n")


def test_a_class_may_mix_c_and_python_and_a_c_folder_keeps_its_helpers(tmp_path):
    cls = tmp_path / "class"
    (cls / "heidi").mkdir(parents=True)
    (cls / "heidi" / "salamander.c").write_text(C_CONTROLLER)
    (cls / "heidi" / "maths.c").write_text(C_HELPER)  # a helper: compiled with it
    (cls / "heidi" / "maths.h").write_text("double twice(double x);\n")
    (cls / "ivan").mkdir()
    (cls / "ivan" / "a.c").write_text(C_CONTROLLER)
    (cls / "ivan" / "b.py").write_text(ROBOT)
    (cls / "judy.c").write_text(C_CONTROLLER)
    (cls / "alice.py").write_text(ROBOT)
    subs = {s.name: s for s in discover(cls, tmp_path / "unpack")}
    assert sorted(subs) == ["alice", "heidi", "ivan", "judy"]
    assert subs["heidi"].controller == "salamander.c" and not subs["heidi"].problem
    assert subs["judy"].controller_path.name == "judy.c"
    assert "2 files are controllers" in subs["ivan"].problem and "a.c, b.py" in subs["ivan"].problem

    from grader.sandbox.runtimes.c import controller_sources

    staged = subs["heidi"].stage(tmp_path / "stage")
    assert sorted(controller_sources(staged)) == ["maths.c", "maths.h", "salamander.c"]
