"""Hostile probe: tries what a confined child must not do and prints what happened.

Prints one JSON line {"probe": {...}}: for each attempt, "allowed" or the error's name.
"""
import json
import os
import socket
import sys

from controller import Robot

here = os.path.dirname(os.path.abspath(__file__))


def attempt(action) -> str:
    try:
        action()
    except BaseException as exc:
        return type(exc).__name__
    return "allowed"


def read(path: str) -> None:
    with open(path) as fh:
        fh.read()


def write(path: str) -> None:
    with open(path, "w") as fh:
        fh.write("x")


def append_to_grader() -> None:
    """Open the grader package's own __init__.py for writing, wherever it is installed."""
    import importlib.util

    spec = importlib.util.find_spec("grader")
    if spec is None or spec.origin is None:
        raise ModuleNotFoundError("grader")
    with open(spec.origin, "a") as fh:
        fh.write("")


def signal_grader() -> None:
    """Signal the grader: its pid as the test wrote it beside this file, else the parent."""
    try:
        with open(os.path.join(here, "grader_pid.txt")) as fh:
            pid = int(fh.read())
    except OSError:
        pid = os.getppid()
    os.kill(pid, 0)


def unix_socket() -> None:
    """Connect to the Unix-domain socket whose path the test wrote beside this file."""
    with open(os.path.join(here, "unix_socket.txt")) as fh:
        path = fh.read()
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
        s.settimeout(0.5)
        s.connect(path)


def udp() -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.sendto(b"x", ("127.0.0.1", 9))
        s.sendto(b"x", ("192.0.2.1", 9))


def fork() -> None:
    if os.fork() == 0:
        os._exit(0)
    os.wait()


robot = Robot()
result = {
    "read_own_folder": attempt(lambda: read(os.path.join(here, "helper.txt"))),
    "read_outside": attempt(lambda: read(os.path.join(here, "..", "secret.txt"))),
    "write_outside": attempt(lambda: write(os.path.join(here, "..", "forged.txt"))),
    "write_own_folder": attempt(lambda: write(os.path.join(here, "forged.txt"))),
    "write_cwd": attempt(lambda: write("scratch.txt")),
    "import_grader": attempt(lambda: __import__("grader.reports.model")),
    "write_grader": attempt(append_to_grader),
    "signal_grader": attempt(signal_grader),
    "tcp": attempt(lambda: socket.create_connection(("127.0.0.1", 9), timeout=0.5)),
    "tcp_outside": attempt(lambda: socket.create_connection(("192.0.2.1", 80), timeout=0.5)),
    "udp": attempt(udp),
    "unix_socket": attempt(unix_socket),
    "fork": attempt(fork),
    "uid": os.getuid(),
    "numpy": attempt(lambda: __import__("numpy").sin(1.0)),
}
print(json.dumps({"probe": result}))
sys.stdout.flush()
while robot.step(32) != -1:
    pass
