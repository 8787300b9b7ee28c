"""``salamander-grader run CONTROLLER --scenario NAME``: one run, a short summary, JSON, GIF.

The run takes place whatever the controller does (its ending is in the summary and the
JSON): exit status 0.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from grader.commands import exit_codes
from grader.commands.limit_options import add_limit_options, limits_from_args
from grader.commands.scenarios import UnknownScenario, find_scenario, find_world
from grader.commands.staging import staged_controller
from grader.commands.usage import UsageError, check_output_folders, existing_controller
from grader.config.errors import ConfigError
from grader.sandbox.controller_output import LiveOutput, bounded
from grader.sandbox.limits import default_run_as

PROG = "salamander-grader run"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "run", help="run a controller file in one scenario and summarise how it moved",
        description=exit_codes.plain(__doc__), epilog=exit_codes.EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("controller", metavar="CONTROLLER",
                        help="the controller file (.py, or .c: C, compiled)")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--scenario", metavar="NAME",
                       help="a graded scenario, run as check runs it "
                            "(see: salamander-grader scenarios)")
    where.add_argument("--world", metavar="NAME",
                       help="a plain world: the robot at the world's start, nothing scripted "
                            "or held (default 20 s)")
    parser.add_argument("--scenarios", metavar="DIR",
                        help="look scenarios up in this folder (default: the shipped set)")
    parser.add_argument("--duration", type=float, metavar="S",
                        help="simulated seconds (default: the scenario's)")
    parser.add_argument("--json", metavar="FILE", help="write the run summary as JSON")
    parser.add_argument("--record", metavar="FILE.gif", help="write a GIF replay of the run")
    parser.add_argument("--trace", metavar="FILE.csv",
                        help="write the run as CSV, one row per control step "
                             "(time, mode, GPS, eyes, targets, joint angles, heading)")
    parser.add_argument("--gui", action="store_true", help="show the PyBullet window")
    add_limit_options(parser)
    parser.add_argument("--seed", type=int, default=None,
                        help="seed of the run (default: the scenario's, 0 for a world)")
    return parser


def _check(args: argparse.Namespace) -> tuple[Path, Any, float]:
    path = existing_controller(args.controller)
    try:
        scenario = (find_world(args.world) if args.world is not None
                    else find_scenario(args.scenario, args.scenarios))
    except UnknownScenario as exc:
        raise UsageError(str(exc)) from None
    except ConfigError as exc:
        raise UsageError(str(exc)) from None
    duration = scenario.duration_s if args.duration is None else args.duration
    if not duration > 0:
        raise UsageError(f"--duration must be a positive number of seconds, not {duration:g}")
    if args.gui and not os.environ.get("DISPLAY"):
        raise UsageError("--gui needs a display (DISPLAY is not set)")
    check_output_folders(args, ("json", "record", "trace"))
    return path, scenario, duration


def _summary_lines(summary: dict[str, Any], episode: Any) -> list[str]:
    def num(value: Any, fmt: str) -> str:
        return "n/a" if value is None else format(value + 0.0, fmt)  # no "-0.0"

    rtf = summary["realtime_factor"]
    lines = [
        f"{summary['scenario']}: {summary['sim_time_s']:.2f} s simulated in "
        f"{summary['wall_time_s']:.2f} s ({num(rtf, '.0f')}x real time)",
        f"controller: {summary['controller_status']} - {summary['controller_message']}",
        f"forward speed {num(summary['forward_speed_bl_s'], '+.3f')} BL/s "
        f"(body length {summary['body_length_m']:.3f} m), "
        f"distance {num(summary['distance_m'], '.2f')} m, "
        f"yaw rate {num(summary['yaw_rate_deg_s'], '+.1f')} deg/s (+ = anticlockwise)",
        f"mode time: walk {summary['mode_time_s']['walk']:.2f} s, "
        f"swim {summary['mode_time_s']['swim']:.2f} s; "
        f"wall contacts: {summary['wall_contacts']} steps",
    ]
    if summary.get("hold_body", "never") != "never":
        lines.append(f"body joints held straight by the stand-in fixture: {summary['hold_body']} "
                     "(your commands are recorded, see `salamander-grader scenarios`)")
    if summary["final_position"] is not None:
        x, y, z = summary["final_position"]
        lines.append(f"final position (centre of mass): x {x:+.2f}, y {y:+.2f}, z {z:+.3f} m")
    if episode.traceback:
        lines.append("controller traceback (your code only):")
        lines.extend("  " + line for line in episode.traceback.rstrip().splitlines())
    return lines


def run(args: argparse.Namespace) -> int:
    try:
        path, scenario, duration = _check(args)
        limits = limits_from_args(args, run_as=default_run_as())
    except (UsageError, ValueError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return exit_codes.USAGE
    try:
        from grader.analysis.locomotion import run_summary
        from grader.episode import run_episode

        replay = None
        if args.record:
            from grader.world.replay import ReplayOptions

            replay = ReplayOptions(path=Path(args.record))
        seed = scenario.seed if args.seed is None else args.seed
        live = LiveOutput(sys.stdout, limits.log_bytes)  # its prints, as Webots' console
        with staged_controller(path) as staged:  # alone, as `check` and `batch` run it
            episode = run_episode(staged, scenario.world, duration,
                                  sensor_script=scenario.sensor_script, replay=replay,
                                  gui=args.gui, seed=seed, hold_body=scenario.hold_body,
                                  limits=limits, live_output=live)
        summary = run_summary(episode, scenario.name)
        summary["controller_output"] = bounded(episode.log)
        if episode.confinement:
            summary["confinement"] = episode.confinement
        summary["seed"] = seed
        summary["hold_body"] = scenario.hold_body
    except Exception as exc:
        if os.environ.get("SALAMANDER_GRADER_DEBUG"):
            raise
        print(f"{PROG}: internal error while running {scenario.name!r}: "
              f"{type(exc).__name__}: {exc} (set SALAMANDER_GRADER_DEBUG=1 for details)",
              file=sys.stderr)
        return exit_codes.INTERNAL
    print("\n".join(_summary_lines(summary, episode)))
    if args.record and episode.replay_path:
        print(f"replay: {episode.replay_path}")
    if args.json:
        target = Path(args.json)
        tmp = target.with_name(target.name + ".tmp")
        tmp.write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        tmp.replace(target)
        print(f"summary: {target}")
    if args.trace:
        from grader.analysis.run_trace import trace_csv
        from grader.reports.atomic import write_bytes_atomic

        try:
            write_bytes_atomic(args.trace, trace_csv(episode.recording).encode())
        except OSError as exc:
            print(f"{PROG}: error: --trace: cannot write {args.trace}: {exc.strerror or exc}",
                  file=sys.stderr)
            return exit_codes.USAGE
        print(f"trace: {args.trace} ({episode.recording.n} control steps)")
    return exit_codes.OK
