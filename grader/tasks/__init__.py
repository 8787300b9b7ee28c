"""The six graded tasks. A task reads recordings (numpy) and never touches PyBullet."""
