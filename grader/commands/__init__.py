"""Subcommands of ``salamander-grader``: modules with ``add_parser(subparsers)``, ``run(args)``."""
