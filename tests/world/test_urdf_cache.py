"""Issue 9 item 7: the robot's URDF is never taken from where a controller could write."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

from grader.world.robot_urdf import urdf_path, urdf_text

PLANTED = "<robot name='planted'></robot>\n"


def test_a_urdf_planted_in_the_old_cache_folder_is_not_used(tmp_path):
    """The old cache was ~/.cache/salamander-grader/salamander-<hash>.urdf, reused by name."""
    digest = hashlib.sha256(urdf_text().encode()).hexdigest()[:16]
    for base in (tmp_path / "cache", tmp_path / "home" / ".cache"):
        (base / "salamander-grader").mkdir(parents=True)
        (base / "salamander-grader" / f"salamander-{digest}.urdf").write_text(PLANTED)
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache"),
           "HOME": str(tmp_path / "home")}
    code = ("from grader.world.robot_urdf import urdf_path\n"
            "print(open(urdf_path()).read() == __import__('grader.world.robot_urdf', "
            "fromlist=['x']).urdf_text())")
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, check=True)
    assert done.stdout.strip() == "True"


def test_the_urdf_cannot_be_changed_once_made():
    path = urdf_path()
    assert Path(path).read_text() == urdf_text()
    try:
        with open(path, "w") as fh:
            fh.write(PLANTED)
    except PermissionError:
        pass
    assert Path(path).read_text() == urdf_text()
