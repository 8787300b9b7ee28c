"""Learning-management systems: reading their submission exports, writing their imports.

* :mod:`~grader.lms.base`: who a submission belongs to (:class:`~grader.lms.base.Student`)
  and the interface every LMS format implements (:class:`~grader.lms.base.LmsFormat`);
* :mod:`~grader.lms.registry`: every format, registered in one place (a contract test
  runs each of them through the same checks);
* :mod:`~grader.lms.moodle`, :mod:`~grader.lms.canvas`, :mod:`~grader.lms.gradescope`:
  one module per LMS.

This package's ``__init__`` imports nothing: :mod:`grader.batch.discovery` uses
:class:`~grader.lms.base.Student` and the formats use discovery's folder rules.
"""
