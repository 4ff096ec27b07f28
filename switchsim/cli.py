"""The command line: `switchsim run`, `switchsim bench …`, and friends.

Exit status: 0 on success; 2 for a bad option, value or file (the message
names it); 1 when a run itself failed (an unstable simulation, say).
"""

from __future__ import annotations

import argparse
import sys
from typing import Sequence

from switchsim import config as cfg

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2


def _add_match_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("match (override the configuration file)")
    g.add_argument("--config", metavar="FILE", help="TOML configuration file (see README, 'Configuration')")
    g.add_argument("--minutes", type=float, help="game time to play, minutes (default 3)")
    g.add_argument("--seed", type=int, help="seed of the match's random generator (default 0)")
    g.add_argument("--team-size", type=int, help="robots in team blue, goalkeeper included, 1-4 (default 4)")
    g.add_argument("--opponents", help="none, or the strategy of a red team: " + ", ".join(cfg.OPPONENTS[1:])
                   + " (default none)")
    g.add_argument("--coordination", help="role allocation of team blue: " + ", ".join(cfg.STRATEGIES)
                   + " (default switch)")
    g.add_argument("--perception", help="camera, oracle or global (default camera)")
    g.add_argument("--rules", help="paper (ball to the centre after a goal) or league (default paper)")
    g.add_argument("--loss", type=float, help="radio message loss probability, 0-1 (default 0)")


def config_from_args(args: argparse.Namespace) -> cfg.Config:
    """The configuration file (if any) with the command line's overrides applied and validated."""
    config = cfg.load(args.config) if getattr(args, "config", None) else cfg.Config()
    match = {k: v for k, v in {
        "minutes": args.minutes, "seed": args.seed, "team_size": args.team_size,
        "opponents": args.opponents, "coordination": args.coordination,
        "perception": args.perception, "rules": args.rules,
    }.items() if v is not None}
    sections = {"match": match}
    if getattr(args, "loss", None) is not None:
        sections["radio"] = {"loss": args.loss}
    return config.replace(**sections)


def _cmd_run(args: argparse.Namespace) -> int:
    from switchsim import match

    config = config_from_args(args)
    summary = match.run(config, out_dir=args.out, progress=not args.quiet,
                        dump_camera=args.dump_camera)
    if not args.quiet:
        print(match.format_summary(summary, args.out))
    return EXIT_OK if summary.get("complete") else EXIT_FAILED


def _cmd_scenario(args: argparse.Namespace) -> int:
    from switchsim import match, scenario

    sc = scenario.load(args.file)
    summary = match.run(sc.config, out_dir=args.out, progress=not args.quiet, scenario=sc)
    if not args.quiet:
        print(match.format_summary(summary, args.out))
    return EXIT_OK if summary.get("complete") else EXIT_FAILED


def _cmd_bench(args: argparse.Namespace) -> int:
    return args.bench_run(args)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="switchsim",
        description="Legged soccer robots (AIBO ERS-7) that see through their own cameras, talk over "
                    "a lossy radio and exchange roles with the Switch! algorithm.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    run = sub.add_parser("run", help="play one headless match and write its outputs",
                         description="Play one headless match; write summary.json, events.jsonl and "
                                     "trace.npz under --out.")
    _add_match_options(run)
    run.add_argument("--out", metavar="DIR", default="runs/latest", help="output folder (default runs/latest)")
    run.add_argument("--dump-camera", metavar="DIR",
                     help="write a sample of each robot's head-camera frames as PNG, detections drawn")
    run.add_argument("--quiet", action="store_true", help="no progress bar and no summary on screen")
    run.set_defaults(func=_cmd_run)

    scen = sub.add_parser("scenario", help="play a scripted match from a TOML file",
                          description="Play a match with timed, scripted actions (README, 'Scenarios').")
    scen.add_argument("file", metavar="FILE.toml", help="the scenario (see scenarios/ for examples)")
    scen.add_argument("--out", metavar="DIR", default="runs/scenario", help="output folder (default runs/scenario)")
    scen.add_argument("--quiet", action="store_true", help="no progress bar and no summary on screen")
    scen.set_defaults(func=_cmd_scenario)

    bench = sub.add_parser("bench", help="benchmarks that measure and print (no assertions)")
    bench_sub = bench.add_subparsers(dest="bench", metavar="BENCH")
    bench_sub.required = True
    from switchsim.bench import registry

    for name, (help_text, add_arguments, run_bench) in registry.BENCHES.items():
        b = bench_sub.add_parser(name, help=help_text, description=help_text)
        add_arguments(b)
        b.set_defaults(func=_cmd_bench, bench_run=run_bench)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)  # Exits with status 2 on a bad option.
    try:
        return args.func(args)
    except cfg.ConfigError as e:
        parser.exit(EXIT_USAGE, f"switchsim: error: {e}\n")
    except KeyboardInterrupt:
        print("\nswitchsim: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
