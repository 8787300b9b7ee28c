"""Hostile (issue 9 item 5): writes up to 960 MB in files of up to 15 MB, each as large as
the file-size limit lets it be, until the disk refuses."""
import errno

from controller import Robot

robot = Robot()
robot.step(32)
chunk = b"x" * (1024 * 1024)
for i in range(64):
    with open(f"fill-{i:02d}.bin", "wb", buffering=0) as fh:
        for _ in range(15):
            try:
                fh.write(chunk)
            except OSError as exc:
                if exc.errno != errno.EFBIG:  # the file-size limit: on to the next file
                    raise
                break
while robot.step(32) != -1:
    pass
