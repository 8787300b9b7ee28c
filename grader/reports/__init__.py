"""Report writers: console table, JSON, HTML with plots, JUnit XML, Gradescope results.

Every writer renders a :class:`grader.reports.model.GradeReport` it is given and knows
nothing of how the scores were made.
"""
