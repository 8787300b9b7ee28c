"""salamander-grader: a PyBullet autograder for the Webots salamander coursework.

The package is layered, one way through it:

    scenario file -> world (robot, arena, water, sensors) -> controller process
    -> recording -> analysis -> task scores -> reports

``grader.world`` is the physics and knows nothing of grading; ``grader.sandbox`` runs
a student's controller in its own process; ``grader.analysis`` and ``grader.tasks``
read recordings only; ``grader.reports`` renders results it is given.
"""

__version__ = "0.1.0"
