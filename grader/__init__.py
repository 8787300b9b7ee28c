"""salamander-grader: a PyBullet autograder for the Webots salamander coursework.

The package is layered, one way through it:

    scenario file -> world (robot, arena, water, sensors) -> controller process
    -> recording -> analysis -> task scores -> reports

``grader.world`` is the physics and knows nothing of grading; ``grader.sandbox`` runs
a student's controller in its own process; ``grader.analysis`` and ``grader.tasks``
read recordings only; ``grader.reports`` renders results it is given.
"""

import os as _os

__version__ = "0.1.0"

# numpy's BLAS (OpenBLAS) starts a thread per core and keeps it spinning between the
# small products a run makes (the eyes' 3x3 by 3x24): a fifth of a run's CPU time, on
# the core another scenario's worker runs on. The grader's parallelism is its processes;
# a value set by the caller is kept. (Before numpy loads, which reads them once.)
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_name, "1")
del _name
