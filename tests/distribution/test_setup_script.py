"""``setup.sh`` on Gradescope's base images as they are, with stand-ins for apt-get and
Python on PATH: what it installs on an Ubuntu 22.04-like image (python3 3.10, PyBullet
has a wheel) and a 24.04-like one (python3 3.12, PyBullet only as source: g++ and the
Python headers), and what it says where it cannot go on.

The stand-ins record every call; the stand-in pip refuses to build from source without
g++ and Python.h, as the real one does. (The real build is measured by hand:
docs/teaching-assistants.md, Gradescope section.)
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from grader.distribution.gradescope_zip import setup_script
from grader.distribution.wheel import oldest_python

#: real tools setup.sh may use, linked into the stand-in PATH (nothing else is on it)
TOOLS = ("bash", "env", "dirname", "sort", "head", "grep", "mkdir", "cp", "touch", "cat", "chmod")

APT_GET = r"""#!/usr/bin/env bash
echo "apt-get $*" >> "$FAKE_LOG"
[ "$1" = install ] || exit 0
for pkg in "$@"; do
  case "$pkg" in
    gcc) for t in cc gcc; do printf '#!/usr/bin/env bash\n' > "$FAKE_BIN/$t";
         chmod +x "$FAKE_BIN/$t"; done ;;
    binutils) printf '#!/usr/bin/env bash\n' > "$FAKE_BIN/addr2line";
              chmod +x "$FAKE_BIN/addr2line" ;;
    g++) printf '#!/usr/bin/env bash\n' > "$FAKE_BIN/g++"; chmod +x "$FAKE_BIN/g++" ;;
    python*-dev) mkdir -p "$FAKE_INCLUDE"; touch "$FAKE_INCLUDE/Python.h" ;;
  esac
done
"""

PYTHON = r"""#!/usr/bin/env bash
echo "python $*" >> "$FAKE_LOG"
if [ "$1" = -c ]; then
  case "$2" in
    *sysconfig.get_paths*) echo "$FAKE_PY_VERSION $FAKE_INCLUDE" ;;
    *runtime_dependencies*) echo "with Python $FAKE_PY_VERSION: pybullet 3.2.7" ;;
    *c_build*) echo "C controllers: ready, cc" ;;
    *) echo "salamander-grader 0.1.0 ready" ;;
  esac
  exit 0
fi
if [ "$1 $2" = "-m venv" ]; then mkdir -p "$3/bin"; cp "$0" "$3/bin/python"; exit 0; fi
if [ "$1 $2 $3" = "-m pip install" ]; then
  case " $* " in *" -r requirements.txt "*) ;; *) exit 0 ;; esac
  [ "$FAKE_WHEELS" = 1 ] && exit 0
  case " $* " in *" --dry-run "*)
    echo "ERROR: No matching distribution found for pybullet==3.2.7" >&2; exit 1 ;;
  esac
  if ! command -v g++ >/dev/null || [ ! -f "$FAKE_INCLUDE/Python.h" ]; then
    echo "error: command 'g++' failed: No such file or directory" >&2; exit 1
  fi
  echo "built pybullet from source" >> "$FAKE_LOG"
fi
"""


def run_setup(tmp: Path, *, version: str, wheels: bool, apt: bool = True,
              headers: bool = False, gxx: bool = False) -> tuple[subprocess.CompletedProcess,
                                                                 list[str]]:
    """setup.sh from the zip, run on a stand-in image; (its result, the calls it made)."""
    source, bin_dir, include = tmp / "source", tmp / "bin", tmp / "include"
    (source / "wheels").mkdir(parents=True)
    (source / "setup.sh").write_text(setup_script())
    (source / "requirements.txt").write_text("pybullet==3.2.7\n")
    (source / "wheels" / "salamander_grader-0.1.0-py3-none-any.whl").write_text("")
    bin_dir.mkdir()
    for tool in TOOLS:
        found = shutil.which(tool)
        assert found, tool
        (bin_dir / tool).symlink_to(found)
    stand_ins = {"python3": PYTHON, **({"apt-get": APT_GET} if apt else {}),
                 **({"g++": "#!/usr/bin/env bash\n"} if gxx else {})}
    for name, text in stand_ins.items():
        (bin_dir / name).write_text(text)
        (bin_dir / name).chmod(0o755)
    if headers:
        include.mkdir()
        (include / "Python.h").write_text("")
    log = tmp / "calls.log"
    log.write_text("")
    env = {"PATH": str(bin_dir), "FAKE_LOG": str(log), "FAKE_BIN": str(bin_dir),
           "FAKE_INCLUDE": str(include), "FAKE_PY_VERSION": version,
           "FAKE_WHEELS": "1" if wheels else "0", "SALAMANDER_VENV": str(tmp / "venv"),
           "HOME": str(tmp)}
    done = subprocess.run([str(bin_dir / "bash"), str(source / "setup.sh")], env=env,
                          capture_output=True, text=True, timeout=60, cwd=tmp)
    return done, log.read_text().splitlines()


def installed(calls: list[str]) -> list[str]:
    return [c.removeprefix("apt-get install -y -q --no-install-recommends ")
            for c in calls if c.startswith("apt-get install")]


def test_ubuntu_22_04_python_3_10_installs_wheels_and_no_build_tools(tmp_path):
    done, calls = run_setup(tmp_path, version="3.10", wheels=True)
    assert done.returncode == 0, done.stderr
    assert installed(calls) == ["python3 python3-venv python3-pip", "gcc libc6-dev binutils"]
    assert "python -m pip install -q -r requirements.txt" in calls
    assert "built pybullet from source" not in calls
    assert "no wheel" not in done.stdout
    assert "salamander-grader 0.1.0 ready" in done.stdout
    assert "C controllers: ready" in done.stdout  # the compiler it installed is used


def test_ubuntu_24_04_python_3_12_builds_pybullet_with_g_plus_plus_and_headers(tmp_path):
    done, calls = run_setup(tmp_path, version="3.12", wheels=False)
    assert done.returncode == 0, done.stderr
    assert installed(calls) == ["python3 python3-venv python3-pip", "gcc libc6-dev binutils",
                                "g++", "python3.12-dev"]
    assert "built pybullet from source" in calls
    assert "no wheel for Python 3.12" in done.stdout
    assert "No matching distribution found for pybullet==3.2.7" in done.stdout
    assert "ready" in done.stdout


def test_an_image_that_has_g_plus_plus_and_headers_installs_neither(tmp_path):
    done, calls = run_setup(tmp_path, version="3.12", wheels=False, headers=True, gxx=True)
    assert done.returncode == 0, done.stderr
    assert installed(calls) == ["python3 python3-venv python3-pip", "gcc libc6-dev binutils"]
    assert "built pybullet from source" in calls


def test_a_python_older_than_requires_python_is_refused_before_any_venv(tmp_path):
    oldest = ".".join(map(str, oldest_python()))
    done, calls = run_setup(tmp_path, version="3.9", wheels=True)
    assert done.returncode == 1
    assert f"the grader needs Python {oldest}+, and python3 is 3.9" in done.stderr
    assert not (tmp_path / "venv").exists()
    assert not [c for c in calls if c.startswith("python -m")]


@pytest.mark.parametrize("version", ["3.10", "3.11", "3.12", "3.13", "4.0"])
def test_every_python_from_requires_python_on_is_accepted(tmp_path, version):
    done, _ = run_setup(tmp_path, version=version, wheels=True)
    assert done.returncode == 0, done.stderr


def test_without_apt_a_source_build_without_g_plus_plus_says_what_to_install(tmp_path):
    done, calls = run_setup(tmp_path, version="3.12", wheels=False, apt=False, headers=True)
    assert done.returncode == 1
    assert "building PyBullet from source needs g++, and there is none" in done.stderr
    assert "python -m pip install -q -r requirements.txt" not in calls


def test_without_headers_it_names_the_package_to_install(tmp_path):
    done, _ = run_setup(tmp_path, version="3.12", wheels=False, apt=False, gxx=True)
    assert done.returncode == 1
    assert "Python.h is missing (install python3.12-dev)" in done.stderr


def test_the_script_is_bash_clean() -> None:
    done = subprocess.run(["bash", "-n"], input=setup_script(), capture_output=True,
                          text=True, timeout=30)
    assert done.returncode == 0, done.stderr
    assert "@" + "MIN_PYTHON@" not in setup_script()
