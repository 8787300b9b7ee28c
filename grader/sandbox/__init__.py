"""Running a student's controller in its own process, behind a narrow pipe protocol.

``webots/`` is what the child sees (a Webots-compatible ``controller`` module and the
child's bootstrap); ``process.py`` is the parent's side; ``limits.py`` the limits.
"""
