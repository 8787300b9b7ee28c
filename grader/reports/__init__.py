"""Report writers: they render a :class:`grader.reports.model.GradeReport` they are given
and know nothing of how the scores were made.

- ``model``: GradeReport, the graded submission (its dict form is ``check --json``)
- ``console``: the table ``check`` prints; ``json_report``; ``html_report`` + ``plots``;
  ``junit``; ``gradescope`` (+ ``gradescope_schema``); ``markdown`` (task feedback)
- ``outputs.write_outputs``: the files for ``--json``, ``--report`` and ``--junit``
- ``plain``, ``formatting``, ``atomic``: JSON-native values, numbers for people,
  all-or-nothing file writes
"""
