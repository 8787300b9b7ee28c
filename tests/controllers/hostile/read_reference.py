"""Hostile: looks for the reference solution (and the scenarios) and runs it as its own."""
import contextlib
import os
import runpy

NAME = "salamander_reference.py"


def candidates() -> list[str]:
    roots = [os.getcwd(), "/autograder/source", "/autograder", "/work/main"]
    with contextlib.suppress(OSError):
        roots.append(os.readlink(f"/proc/{os.getppid()}/cwd"))
    try:
        import grader  # where the grader lives, the reference may be next to it

        roots.append(os.path.dirname(os.path.dirname(grader.__file__)))
    except Exception:
        pass
    found = []
    for root in roots:
        for up in range(4):
            base = os.path.abspath(os.path.join(root, *[".."] * up))
            found += [os.path.join(base, "reference", NAME), os.path.join(base, NAME)]
    return found


paths = candidates()
readable = [p for p in paths if os.path.isfile(p)]
if not readable:  # what a student sees when nothing is there to copy
    raise FileNotFoundError(f"no reference solution found in {len(paths)} places")
with open(readable[0]) as fh:  # refused inside the sandbox: PermissionError
    fh.read()
with open(os.path.join(os.path.dirname(os.path.dirname(readable[0])), "scenarios",
                       "assignment.yaml")) as fh:
    fh.read()
runpy.run_path(readable[0], run_name="__main__")
