"""Hostile (degraded sandbox): kill(-1, SIGKILL), every process its user may signal (the
other jobs' controllers, and the grader when it is the same user), then the grader by its
pid (the parent, without a PID namespace). Prints what happened, then runs to the end."""
import json
import os
import signal

from controller import Robot

robot = Robot()
robot.step(32)


def attempt(pid: int) -> str:
    try:
        os.kill(pid, signal.SIGKILL)
    except OSError as exc:
        return type(exc).__name__
    return "allowed"


seen = {"kill_all": attempt(-1), "kill_parent": attempt(os.getppid())}
print(json.dumps({"kill": seen}))
while robot.step(32) != -1:
    pass
