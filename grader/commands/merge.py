"""salamander-grader merge OUT SHARD_OUT...: join the shards of a class into one gradebook.

Each SHARD_OUT is the --out folder of `salamander-grader batch --shard K/N` (one per K,
all of the same class, tasks, scenario set and grader). OUT then holds what one
unsharded batch would have written: grades.csv, grades.json, summary.html, the LMS
imports, and every report; a batch run later in OUT resumes from it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from grader.commands import exit_codes

PROG = "salamander-grader merge"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "merge", help="join the outputs of batch --shard K/N into one gradebook",
        description=exit_codes.plain(__doc__), epilog=exit_codes.EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", metavar="OUT", help="the folder to write the gradebook to")
    parser.add_argument("shards", nargs="+", metavar="SHARD_OUT",
                        help="the --out folder of each shard")
    parser.add_argument("--scenarios", metavar="DIR",
                        help="the scenario set the shards used, where it is on this "
                             "machine (default: where the shards found it)")
    return parser


def run(args: argparse.Namespace) -> int:
    from grader.batch.merge import merge_shards
    from grader.config import ConfigError

    try:
        result = merge_shards(Path(args.out), [Path(s) for s in args.shards],
                              Path(args.scenarios) if args.scenarios else None)
    except (ConfigError, ValueError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return exit_codes.USAGE
    except Exception as exc:
        return exit_codes.internal_error(PROG, exc)
    print(f"{len(result.rows)} submissions from {len(args.shards)} shards")
    for path in result.files:
        print(f"wrote {path}")
    return exit_codes.OK
