"""Degraded sandboxes, simulated: the grader run in a subprocess whose kernel "lacks" a part.

* ``no_namespaces``: a seccomp filter refuses ``unshare``, ``setns`` and ``clone`` with a
  namespace flag (EPERM; ``clone3``: ENOSYS), as Docker's default profile and a laptop
  that restricts user namespaces do;
* ``no_landlock``: the same filter answers Landlock's three system calls ENOSYS, as a
  kernel built without it;
* ``docker_caps``: the capability bounding set is cut to Docker's default 14, so that the
  grader, root, has no CAP_SYS_ADMIN or CAP_DAC_READ_SEARCH (``drop`` takes more away).

:func:`run_grader` runs a controller in a fake world under any mix of these and returns
what the grader saw. :func:`reachable_python` is an interpreter every user can enter (this
machine's own lives in /root), for the runs whose controller switches to ``nobody``
without a capability to read more. Every test that uses them skips only where the kernel
cannot do it (:func:`simulation_works`).
"""

from __future__ import annotations

import atexit
import ctypes
import errno
import functools
import json
import os
import shutil
import stat
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from grader.sandbox.webots import _grader_seccomp as sc

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
#: Docker's default capabilities: CHOWN, DAC_OVERRIDE, FOWNER, FSETID, KILL, SETGID,
#: SETUID, SETPCAP, NET_BIND_SERVICE, NET_RAW, SYS_CHROOT, MKNOD, AUDIT_WRITE, SETFCAP
DOCKER_CAPS = frozenset({0, 1, 3, 4, 5, 6, 7, 8, 10, 13, 18, 27, 29, 31})
CAP_SETUID = 7
_PR_CAPBSET_DROP = 24
_LANDLOCK = {"landlock_create_ruleset": 444, "landlock_add_rule": 445,
             "landlock_restrict_self": 446}


def _filter(no_namespaces: bool, no_landlock: bool) -> list[tuple[int, int, int, int]]:
    numbers = sc._ARCHES[os.uname().machine][1]
    refuse: list[tuple[int, int]] = []
    if no_namespaces:
        refuse += [(numbers["unshare"], errno.EPERM), (numbers["setns"], errno.EPERM),
                   (numbers["clone3"], errno.ENOSYS)]
    if no_landlock:
        refuse += [(nr, errno.ENOSYS) for nr in _LANDLOCK.values()]
    code = [(sc._LD_W_ABS, 0, 0, sc._OFF_NR)]
    for nr, err in refuse:
        code += [(sc._JEQ_K, 0, 1, nr), (sc._RET_K, 0, 0, sc._RET_ERRNO | err)]
    if no_namespaces:
        code += [(sc._JEQ_K, 0, 3, numbers["clone"]), (sc._LD_W_ABS, 0, 0, sc._OFF_ARG0),
                 (sc._JSET_K, 0, 1, sc._CLONE_NAMESPACES),
                 (sc._RET_K, 0, 0, sc._RET_ERRNO | errno.EPERM)]
    code.append((sc._RET_K, 0, 0, sc._RET_ALLOW))
    return code


def preexec(*, no_namespaces: bool = False, no_landlock: bool = False,
            docker_caps: bool = False, drop: frozenset[int] = frozenset(),
            uid: int | None = None) -> Callable[[], None]:
    """What the grader's process does before it starts: the degradations asked for.
    ``uid``: then become that (non-root) user."""
    code = _filter(no_namespaces, no_landlock) if (no_namespaces or no_landlock) else None

    def apply() -> None:
        libc = ctypes.CDLL(None, use_errno=True)
        if code is not None:
            filters = (sc._SockFilter * len(code))(*[sc._SockFilter(*i) for i in code])
            prog = sc._SockFprog(len(code), filters)
            if libc.prctl(sc._PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 or libc.prctl(
                    sc._PR_SET_SECCOMP, sc._SECCOMP_MODE_FILTER, ctypes.byref(prog), 0, 0):
                os._exit(97)
        if docker_caps or drop:
            keep = (DOCKER_CAPS if docker_caps else frozenset(range(64))) - drop
            for cap in range(64):
                if cap not in keep:
                    libc.prctl(_PR_CAPBSET_DROP, cap, 0, 0, 0)  # EINVAL past the last: fine
        if uid is not None:
            os.setgroups([])
            os.setgid(uid)
            os.setuid(uid)

    return apply


_SCRIPT = r"""
import json, os, shutil, sys, tempfile
sys.path.insert(0, sys.argv[4])
from fake_simulation import FakeSimulation
from grader.episode import run_in_simulation
from grader.sandbox.host import SandboxError
from grader.sandbox.limits import Limits
src, duration, limits = sys.argv[1], float(sys.argv[2]), json.loads(sys.argv[3])
folder = tempfile.mkdtemp(prefix="grader-test-")
os.chmod(folder, 0o755)  # as a staged submission is: the child's user may read it
path = shutil.copy(src, folder)
try:
    ep = run_in_simulation(path, lambda: FakeSimulation(duration), world="fake",
                           duration_s=duration, limits=Limits(**limits))
    out = {"status": ep.status, "message": ep.message, "confinement": ep.confinement,
           "log": ep.log, "rows": ep.recording.n}
except SandboxError as exc:
    out = {"sandbox_error": str(exc)}
finally:
    shutil.rmtree(folder, ignore_errors=True)
print("RESULT " + json.dumps(out))
"""


def run_grader(controller: Path, limits: dict[str, object], *, duration_s: float = 0.5,
               python: str = sys.executable, env: dict[str, str] | None = None,
               timeout: float = 60.0, **degrade: object) -> dict[str, object]:
    """Run ``controller`` in a fake world, the grader degraded as ``degrade`` says
    (:func:`preexec`'s options); what the episode was, or ``sandbox_error``."""
    proc = subprocess.run(
        [python, "-c", _SCRIPT, str(controller), str(duration_s), json.dumps(limits),
         str(HERE)],
        capture_output=True, text=True, timeout=timeout, cwd="/",
        preexec_fn=preexec(**degrade),  # type: ignore[arg-type]
        env=env if env is not None else {**os.environ, "HOME": os.environ.get("HOME", "/")})
    line = next((x for x in proc.stdout.splitlines() if x.startswith("RESULT ")), None)
    assert line is not None, (proc.returncode, proc.stdout[-2000:], proc.stderr[-3000:])
    return json.loads(line[len("RESULT "):])


_PROBE = r"""
import json, os
from grader.sandbox import host
from grader.sandbox.webots import _grader_confine
caps = int(next(l for l in open("/proc/self/status") if l.startswith("CapBnd")).split()[1], 16)
print(json.dumps({"namespaces": host.namespaces_available(), "landlock": host.landlock_abi(),
                  "read_search": host.has_read_search(), "bounding": caps}))
"""


@functools.cache
def what_the_grader_sees(**degrade: bool) -> dict[str, object]:
    """What a grader started under ``degrade`` finds (for the fixture's own check)."""
    proc = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True,
                          timeout=30, preexec_fn=preexec(**degrade))
    if proc.returncode != 0:
        return {}
    return json.loads(proc.stdout)


def simulation_works(**degrade: bool) -> str:
    """"" when this kernel lets the fixture take away what ``degrade`` says, else why not."""
    if os.uname().machine not in sc._ARCHES:
        return f"no seccomp numbers for {os.uname().machine}"
    if degrade.get("docker_caps") and os.geteuid() != 0:
        return "a capability set like Docker's is root's (the grader runs as root there)"
    seen = what_the_grader_sees(**degrade)
    if not seen:
        return "this kernel refused the fixture's seccomp filter or capability drop"
    if degrade.get("no_namespaces") and seen["namespaces"]:
        return "namespaces still available under the filter"
    if degrade.get("no_landlock") and seen["landlock"]:
        return "Landlock still available under the filter"
    if not degrade.get("no_landlock") and not seen["landlock"]:
        return "this kernel has no Landlock to keep"
    if degrade.get("docker_caps") and (seen["read_search"] or seen["namespaces"]):
        return "the capability bounding set did not take"
    return ""


@functools.cache
def reachable_python() -> str:
    """An interpreter (and the grader's packages) that every user can enter: a venv of
    the system's Python of this version in a folder open to all, seeing this venv's
    packages. "" where there is no such Python."""
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    base = shutil.which(version, path="/usr/bin:/usr/local/bin:/bin")
    if base is None:
        return ""
    folder = Path(tempfile.mkdtemp(prefix="grader-test-python-"))
    atexit.register(shutil.rmtree, folder, True)  # whichever test made it
    os.chmod(folder, 0o755)
    venv = folder / "venv"
    if subprocess.run([base, "-m", "venv", "--without-pip", str(venv)],
                      capture_output=True).returncode != 0:
        return ""
    packages = [p for p in sys.path if p.endswith("site-packages")]
    site = venv / "lib" / version / "site-packages"
    (site / "salamander_test.pth").write_text(
        "import site; " + "; ".join(f"site.addsitedir({p!r})" for p in packages) + "\n")
    import grader

    _open_to_others([Path(grader.__file__).parent, *map(Path, packages),
                     Path(__file__).resolve().parent])
    python = str(venv / "bin" / "python")
    check = subprocess.run([python, "-c", "import grader, numpy"], capture_output=True)
    return python if check.returncode == 0 else ""


def _open_to_others(paths: list[Path]) -> None:
    """Let other users enter the folders down to ``paths`` (the x bit only, as the
    grader's own message advises a TA to), for a checkout or venv in a private folder
    (``mktemp -d``). Left so at exit: another test process may still be using them."""
    for path in paths:
        for folder in [path.resolve(), *path.resolve().parents]:
            try:
                mode = folder.stat().st_mode
                if not mode & stat.S_IXOTH and folder.stat().st_uid == os.geteuid():
                    os.chmod(folder, stat.S_IMODE(mode) | stat.S_IXOTH)
            except OSError:
                pass


def remove_reachable_python() -> None:
    python = reachable_python()
    if python:
        shutil.rmtree(Path(python).parents[2], ignore_errors=True)


def installation_closed_to_others() -> bool:
    """Whether this machine's own Python sits where other users cannot go (/root/...)."""
    from grader.sandbox.host import _unreachable

    return _unreachable(Path(os.__file__).parent) is not None


ROOT_ONLY = os.geteuid() == 0
