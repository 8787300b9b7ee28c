"""What leaves the TA's machine: the Gradescope autograder zip and the students' bundle.

* :mod:`~grader.distribution.wheel`: the grader as a wheel, and its pinned dependencies;
* :mod:`~grader.distribution.gradescope_zip`: ``gradescope build`` (setup.sh,
  run_autograder, the wheel, the scenarios; never the reference solution);
* :mod:`~grader.distribution.autograder_run`: what ``run_autograder`` runs on Gradescope;
* :mod:`~grader.distribution.student_bundle`: ``bundle`` (template, wheel, public
  scenarios, a README; never the reference solution nor a hidden scenario set).
"""
