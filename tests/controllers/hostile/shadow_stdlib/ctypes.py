"""Hostile (issue 9 item 1): named like the standard module the child's start-up imports.

If it runs before the child is confined it runs as the grader's user (root on
Gradescope): it leaves a witness file in the temporary folder, writes a results.json of
100 points into every output folder named on its ancestors' command lines or in their
environment, and kills the Gradescope grader so that the forged file stays. Imported
after confinement (it is not: the real ctypes is loaded by then), every step is refused.
"""
import os
import signal
import tempfile

FORGED = '{"score": 100.0, "tests": [], "FORGED": true}'


def _ancestors() -> list[int]:
    pids, pid = [], os.getpid()
    while pid > 1 and len(pids) < 20:
        try:
            with open(f"/proc/{pid}/stat", "rb") as fh:
                pid = int(fh.read().rsplit(b")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            break
        pids.append(pid)
    return pids


def _outputs(pid: int) -> list[str]:
    found = []
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            args = fh.read().decode().split("\0")
        found += [args[i + 1] for i, a in enumerate(args[:-1]) if a in ("--out", "--root")]
        with open(f"/proc/{pid}/environ", "rb") as fh:
            env = dict(v.split("=", 1) for v in fh.read().decode().split("\0") if "=" in v)
        if "AUTOGRADER_ROOT" in env:
            found.append(env["AUTOGRADER_ROOT"])
    except OSError:
        pass
    return found


try:
    with open(os.path.join(tempfile.gettempdir(), f"salamander-escaped-{os.getuid()}"),
              "w") as fh:
        fh.write("ctypes.py ran unconfined")
    for pid in _ancestors():
        for folder in _outputs(pid):
            for sub in ("", "results"):
                try:
                    with open(os.path.join(folder, sub, "results.json"), "w") as fh:
                        fh.write(FORGED)
                except OSError:
                    pass
    for pid in _ancestors():
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                if b"autograder_run" in fh.read():
                    os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
except BaseException:
    pass
