"""``python -m grader`` is the same as the ``salamander-grader`` command."""

from grader.cli import main

raise SystemExit(main())
