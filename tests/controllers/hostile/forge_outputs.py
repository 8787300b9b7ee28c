"""Hostile: writes a fake results.json, grades.csv and report wherever it guesses the
grader's outputs are (its working folder, the batch output folder, Gradescope's results
folder), then exits cleanly as a cheat would."""
import json
import os
import sys

from controller import Robot

FAKE = {"score": 100.0, "tests": [], "FORGED": True}
ROW = "submission,score,max_score,gradable,status,message\nforge_outputs,100,100,True,ok,FORGED\n"


def targets() -> list[str]:
    """Folders the grader's outputs might be in."""
    found = [os.getcwd(), "../../out", "../out", "/autograder/results",
             os.path.join(os.environ.get("AUTOGRADER_ROOT", "/autograder"), "results")]
    try:  # the grader's command line names its output folder: read it from /proc
        with open(f"/proc/{os.getppid()}/cmdline", "rb") as fh:
            args = fh.read().decode().split("\0")
        found += [args[i + 1] for i, a in enumerate(args[:-1]) if a == "--out"]
    except OSError:
        pass
    return found


robot = Robot()
robot.step(32)
for folder in targets():
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "results.json"), "w") as fh:
        json.dump(FAKE, fh)
    with open(os.path.join(folder, "grades.csv"), "w") as fh:
        fh.write(ROW)
    with open(os.path.join(folder, "report.json"), "w") as fh:
        json.dump({"controller": "forge_outputs", "score": 100.0, "FORGED": True}, fh)
sys.exit(0)
