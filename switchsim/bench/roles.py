"""Role quality: does the team hold still, hand over fast, and agree on one striker?

    switchsim bench roles [--seeds 0 1] [--minutes 2] [--variants switch noswitch]
                          [--perceptions global camera] [--radios none loss30 burst40]
                          [--workers 2] [--out runs/bench-roles]

For every variant (a strategy plus coordination options, `VARIANTS`), every
perception level and every radio (`RADIOS`), it plays:

- **open play**: one match per seed, `--minutes` long, 4 robots, no opponents;
- **held robots**: the paper's §5.2 test with more placements. The three field
  players are held where they kick off (trunks fixed, legs and head free) and
  the referee puts the ball 0.28 m in front of one, then another, every
  `--window` seconds (`PLACEMENTS`, every ordered pair of robots once).

and prints, for the blue team as the robots themselves believe it:

| column | meaning |
|---|---|
| one striker | share of the match time with exactly one field player believing it is striker |
| changes/min | role changes of the field players per minute; "calm": those outside the `RESTART_S` after each restart (kick-off, ball to the centre, out, stuck ball) |
| striker/goal | changes of who is striker (a robot taking the role) per goal scored; "calm": outside restarts |
| first touch | mean seconds from a restart to the first touch of the ball |
| contact | seconds a minute with two teammates touching |
| held: handover | per placement, seconds until the robot nearest the new ball is striker for good (its window's end); mean and worst |
| held: ≤1 s | placements whose handover took at most 1.0 s |
| held: changes | role changes in the team per placement, mean and worst |

Results go to `roles.csv` (one row per match) and `roles.png` beside it in
`--out` (the figures, tables and plots: `switchsim.bench.roles_figures`). Game time never depends on wall time, so these figures do not depend
on the machine's load.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import dataclasses
import json
import math
import multiprocessing
import pathlib
import sys
from typing import Any, Mapping, Sequence

from switchsim import arg_types
from switchsim.config import CAMERA_MODELS
from switchsim.bench.roles_figures import (HANDOVER_TARGET_S, RESTART_S, TEAM, _field_players,  # noqa: F401 - re-exported
                                           aggregate, format_table, format_targets, held_figures,
                                           open_play_figures, role_changes, targets, write_csv, write_plot,
                                           write_sweep_plot)

AHEAD_M = 0.28  # Metres: how far in front of a held robot the ball is put.
WINDOW_S = 8.0  # Seconds between two placements of the held-robots run.
HELD = (2, 3, 4)  # Player numbers held in the held-robots run.
# Which held robot gets the ball next: every ordered pair once, starting after a first
# placement in front of player 2 (the settling window, not counted).
PLACEMENTS = (2, 3, 4, 2, 4, 3, 2)

# Radios: the three settings. "burst40": 40 % loss in bursts of 8 messages, delivered
# 0.15 s late plus up to 0.1 s of jitter, as an 802.11b link in a crowded hall behaves.
RADIOS: Mapping[str, Mapping[str, float]] = {
    "none": {"loss": 0.0},
    "loss30": {"loss": 0.3},
    "burst40": {"loss": 0.4, "burst_length": 8.0, "latency_s": 0.15, "jitter_s": 0.1},
}

# Variants: (strategy, [coordination] overrides). "switch" is the paper's algorithm with this
# repository's defaults; the others each add one named, measured option (`coordination.config`).
# The defaults (`coordination.config`) include the radio fixes and `confirm_s` = 0.25 s, chosen by
# the sweeps in docs/coordination.md; "switch-plain" is the paper's plain greedy switch as it was
# before them (no wait, rows aged by the time since sending, a 1.5-s timeout, no claim).
PLAIN = {"confirm_s": 0.0, "age_heard_rows": True, "teammate_timeout": 1.5, "striker_claim": False}
VARIANTS: Mapping[str, tuple[str, Mapping[str, Any]]] = {
    "switch": ("switch", {}),
    "switch-plain": ("switch", PLAIN),
    # The defaults without the wait, and without the radio fixes.
    "switch-no-confirm": ("switch", {"confirm_s": 0.0}),
    "switch-short-rows": ("switch", {"age_heard_rows": True, "teammate_timeout": 1.5, "striker_claim": False}),
    # Decide only on its own 5 Hz send round, not again on every message heard.
    "switch-own-round": ("switch", {**PLAIN, "decide_on": "own_round"}),
    # B-Human's stability bonus for the current striker, on top of REC.
    "switch-hold": ("switch", {**PLAIN, "striker_hold_bonus": 0.6}),
    # Take a new role only after the allocation has offered it for one message round (0.25 s).
    "switch-confirm": ("switch", {**PLAIN, "confirm_s": 0.25}),
    # As switch-confirm, but a clear and fresh change of striker (by `confirm_margin`) is taken at once.
    "switch-confirm-margin": ("switch", {**PLAIN, "confirm_s": 0.25, "confirm_margin": 0.3}),
    # As switch-confirm, but a change that follows the striker giving the ball up (it lost the ball;
    # nobody else claims it with a ball of its own) is taken at once (`confirm_given_up`).
    "switch-confirm-given-up": ("switch", {**PLAIN, "confirm_s": 0.25, "confirm_given_up": True}),
    # A heard row stands as it was sent until its robot times out (`teammate_timeout`), instead of
    # ageing its ball by the time since it was sent: with a bursty radio the silence is not news.
    "switch-stand-rows": ("switch", {**PLAIN, "age_heard_rows": False}),
    # The radio fixes (docs/coordination.md, "The bursty radio"): a heard row stands as sent and its
    # robot stays in the allocation for 4 s (a burst of 8 lost messages at 5 Hz is 1.6 s, and bursts
    # are geometric: a third outlast 1.6 s, one in seven 3 s), plus the explicit striker claim with its tie-break.
    "switch-long-rows": ("switch", {**PLAIN, "age_heard_rows": False, "teammate_timeout": 4.0}),
    "switch-claim": ("switch", {**PLAIN, "age_heard_rows": False, "teammate_timeout": 4.0, "striker_claim": True}),
    # The world-model fixes off: a robot that looked away says "lost", own row with the role held now.
    "switch-raw": ("switch", {**PLAIN, "team_ball_distance": False, "own_role_as_sent": False}),
    # The head behaviours off (`[coordination] centring_tracker`, `search_glances`, `gaze_give_up`),
    # one at a time and all three, to tell which one changes open play.
    "switch-plain-tracker": ("switch", {**PLAIN, "centring_tracker": False}),
    "switch-no-glances": ("switch", {**PLAIN, "search_glances": False}),
    "switch-no-gaze-give-up": ("switch", {**PLAIN, "gaze_give_up": False}),
    "switch-head-off": ("switch", {**PLAIN, "centring_tracker": False, "search_glances": False, "gaze_give_up": False}),
    # The fifth round's fixes (docs/coordination.md, "Fifth round"), each off in turn: the search's looks
    # timed from the head's arrival, the team ball looked at only within the pan's reach, and (a
    # [match] setting, `VARIANT_MATCH`) the odometry left out while the walking trunk does not move.
    "switch-no-arrival": ("switch", {"glance_on_arrival": False}),
    "switch-gaze-any": ("switch", {"gaze_in_reach": False}),
    "switch-odometry-always": ("switch", {}),
    # The sixth round's options (docs/coordination.md, "Sixth round"): the margin's skip of the wait for
    # a clear, fresh change of striker (`confirm_margin`) at any range of the new striker's ball
    # (`confirm_range` 0: the fifth round's `switch-margin`) or only within 1 m (the default range); the
    # search started over when the team ball has just gone (`search_restart`); and both.
    # Both are the defaults since session 9 ("The sixth round's options as defaults"), so each variant
    # names both settings, and `switch-fifth` is the fifth round's defaults (the wait always, the sweep
    # carried on).
    "switch-margin": ("switch", {"confirm_margin": 0.3, "confirm_range": 0.0, "search_restart": False}),
    "switch-margin-near": ("switch", {"confirm_margin": 0.3, "search_restart": False}),
    "switch-restart": ("switch", {"confirm_margin": 0.0, "search_restart": True}),
    "switch-margin-restart": ("switch", {"confirm_margin": 0.3, "search_restart": True}),
    "switch-fifth": ("switch", {"confirm_margin": 0.0, "search_restart": False}),
    # The defaults with the lost robot's whole-pan landmark scan (a [match] setting, `landmark_scan`).
    "switch-scan": ("switch", {}),
    # The ball side of issue 13's open play (docs/camera_model.md, "A ball near the robot"): the own
    # ball belief moved with the pose's corrections (a [match] setting, on by default) off, and the
    # near-ball hold of the own row (off by default) on.
    "switch-no-reanchor": ("switch", {}),
    "switch-near-hold": ("switch", {"near_hold_m": 0.5}),
    # Relayed rows (gossip, docs/coordination.md, "Seventh round"): each message also carries the
    # latest row the sender holds of each teammate, so a robot deaf to one teammate in a loss burst
    # still gets its row through another (`relay_rows`).
    "switch-relay": ("switch", {"relay_rows": True}),
    "noswitch": ("noswitch", {}),
}
# [match] settings of a variant, beside its [coordination] ones (only those that need some).
VARIANT_MATCH: Mapping[str, Mapping[str, Any]] = {
    "switch-odometry-always": {"trunk_motion_test": False},
    "switch-scan": {"landmark_scan": True},
    "switch-no-reanchor": {"ball_reanchor": False},
}
DEFAULT_VARIANTS = ("switch", "switch-plain", "switch-own-round", "switch-hold", "switch-confirm", "noswitch")

PERCEPTIONS = ("global", "camera")


@dataclasses.dataclass(frozen=True)
class Job:
    kind: str  # "open" or "held".
    variant: str
    perception: str
    radio: str
    seed: int
    minutes: float
    window: float = WINDOW_S
    options: tuple[tuple[str, Any], ...] = ()  # Extra [coordination] settings (a --sweep point).
    camera_model: str = "ers7"  # [match] camera_model (camera perception only; docs/camera_model.md).

    def label(self) -> str:
        return f"{self.kind} {self.variant} {self.perception} {self.radio} seed {self.seed}"


def build_config(job: Job, variants: Mapping[str, tuple[str, Mapping[str, Any]]] = VARIANTS):
    """The match configuration of `job`."""
    from switchsim import config as cfg

    name = job.variant.split(" ")[0]
    strategy, options = variants[name]
    options = {**options, **dict(job.options)}
    match = {"perception": job.perception, "seed": job.seed, "coordination": strategy, "team_size": 4,
             "camera_model": job.camera_model, **VARIANT_MATCH.get(name, {})}
    if job.kind == "held":
        match.update(minutes=job.window * len(PLACEMENTS) / 60.0, stuck_ball_s=0.0)
    else:
        match.update(minutes=job.minutes)
    return cfg.Config().replace(match=match, radio=dict(RADIOS[job.radio]), coordination=dict(options))


def play_held(match, window: float, placements: Sequence[int] = PLACEMENTS) -> list[tuple[float, str]]:
    """Hold the field players where they stand and put the ball in front of each in turn.

    `placements`: the player numbers (of `HELD`) the ball goes before, one every `window` s.

    Returns [(placement time, name of the robot the ball was put before), …]. The hold
    and the placements are the scenario verbs `hold` and `place_ball` (`switchsim.scenario`).
    """
    held = {}
    for p in HELD:
        i = match.names.index(f"{TEAM}/{p}")
        match.stepper.holds.hold(i)
        held[p] = i
    out = []
    ticks = int(round(window / match.tick_dt))
    for p in placements:
        qpos = match.stepper.holds.pose(held[p])
        # Heading from the held trunk's quaternion (w, x, y, z): yaw about z.
        w, x, y, z = qpos[3:7]
        heading = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        bx, by = qpos[0] + AHEAD_M * math.cos(heading), qpos[1] + AHEAD_M * math.sin(heading)
        match.place_ball(float(bx), float(by))
        match.events.add(match.data.time, "scenario", do="place_ball", x=float(bx), y=float(by))
        out.append((float(match.data.time), f"{TEAM}/{p}"))
        for _ in range(ticks):
            match.tick()
    return out


def play(job: Job) -> dict[str, Any]:
    """Play one job; its figures (a flat dict, with the job's fields)."""
    from switchsim import match as match_lib

    config = build_config(job)
    m = match_lib.Match(config)
    try:
        if job.kind == "held":
            placements = play_held(m, job.window)
            summary = m.summary()
            summary["game_time_s"] = float(m.data.time)
            figures = held_figures(summary, m.events.events, m.names, placements, float(m.data.time))
        else:
            m.play()
            summary = m.summary()
            summary["game_time_s"] = float(m.data.time)
            figures = open_play_figures(summary, m.events.events, m.names)
    finally:
        m.close()
    return {**dataclasses.asdict(job), **figures}


# --- aggregation and output ------------------------------------------------------------------

def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seeds", type=arg_types.seed, nargs="+", default=[0, 1], help="match seeds (default 0 1)")
    parser.add_argument("--minutes", type=arg_types.minutes, default=2.0,
                        help="game minutes per open-play match (default 2)")
    parser.add_argument("--variants", nargs="+", default=list(DEFAULT_VARIANTS), choices=list(VARIANTS),
                        help=f"variants to play (default {' '.join(DEFAULT_VARIANTS)}; also: "
                             f"{' '.join(v for v in VARIANTS if v not in DEFAULT_VARIANTS)})")
    parser.add_argument("--sweep", nargs="+", metavar=("KEY", "VALUE"),
                        help="play each variant at each VALUE of the [coordination] setting KEY "
                             "(e.g. --sweep rec 0 0.3 0.6 1.0), and plot the calm figures against it")
    parser.add_argument("--perceptions", nargs="+", default=list(PERCEPTIONS), choices=PERCEPTIONS,
                        help="perception levels (default global camera)")
    parser.add_argument("--radios", nargs="+", default=list(RADIOS), choices=list(RADIOS),
                        help=f"radios (default all: {' '.join(RADIOS)})")
    parser.add_argument("--kinds", nargs="+", default=["open", "held"], choices=["open", "held"],
                        help="open play, held robots, or both (default both)")
    parser.add_argument("--camera-model", choices=CAMERA_MODELS, default="ers7",
                        help="the head camera of camera-perception matches: ers7 (the modelled ERS-7 camera) "
                             "or ideal (the render as it is) (default ers7; docs/camera_model.md)")
    parser.add_argument("--window", type=arg_types.positive_float, default=WINDOW_S,
                        help=f"seconds between two held-robot placements (default {WINDOW_S:g})")
    parser.add_argument("--workers", type=arg_types.int_range(1, arg_types.MAX_WORKERS), default=1,
                        help="worker processes (default 1)")
    parser.add_argument("--out", type=arg_types.out_dir, default="runs/bench-roles",
                        help="folder for roles.csv and roles.png (default runs/bench-roles)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def header(args: argparse.Namespace) -> str:
    """The table's first line: what was played (only the kinds and perceptions asked for)."""
    parts = [f"seeds {' '.join(map(str, args.seeds))}"]
    if "open" in args.kinds:
        parts.append(f"{args.minutes:g} min open play")
    if "held" in args.kinds:
        parts.append(f"held windows {args.window:g} s × {len(PLACEMENTS) - 1} placements")
    parts.append("4 robots")
    parts.append(f"perception {' '.join(args.perceptions)}")
    if "camera" in args.perceptions:
        parts.append(f"camera model {args.camera_model} (camera perception)")
    return "bench roles: " + ", ".join(parts)


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    points: list[tuple[str, tuple[tuple[str, Any], ...]]] = [("", ())]
    if args.sweep:
        if len(args.sweep) < 2:
            print("bench roles: --sweep needs a KEY and at least one VALUE", file=sys.stderr)
            return 2
        key, values = args.sweep[0], args.sweep[1:]
        try:
            numbers = [float(v) for v in values]
        except ValueError:
            print(f"bench roles: --sweep {key}: values must be numbers, got {' '.join(values)}", file=sys.stderr)
            return 2
        from coordination.config import CoordinationConfig
        if key not in {f.name for f in dataclasses.fields(CoordinationConfig)}:
            print(f"bench roles: --sweep {key!r} is not a [coordination] setting", file=sys.stderr)
            return 2
        try:
            for x in numbers:
                CoordinationConfig(**{key: x})
        except ValueError as e:
            print(f"bench roles: --sweep {key}: {e}", file=sys.stderr)
            return 2
        points = [(f" {key}={x:g}", ((key, x),)) for x in numbers]
    jobs = [Job(kind, v + suffix, p, radio, seed, args.minutes, args.window, options, args.camera_model)
            for kind in args.kinds for p in args.perceptions for radio in args.radios
            for v in args.variants for suffix, options in points for seed in args.seeds]
    rows: list[dict[str, Any]] = []
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    partial = out / "roles-partial.jsonl"  # Each match's row as it ends: an interrupted run keeps them.
    partial.unlink(missing_ok=True)

    def done(row: dict[str, Any]) -> None:
        rows.append(row)
        with open(partial, "a", encoding="utf-8") as f:
            f.write(json.dumps(row) + "\n")
        bar.update(1)

    # Camera matches render on a second thread: one worker already fills two cores.
    bar = tqdm(total=len(jobs), unit="match", desc="bench roles", disable=args.quiet)
    if args.workers == 1:
        for job in jobs:
            done(play(job))
    else:
        ctx = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(args.workers, mp_context=ctx) as pool:
            futures = {pool.submit(play, job): job for job in jobs}
            for f in cf.as_completed(futures):
                done(f.result())
    bar.close()
    rows.sort(key=lambda r: (r["kind"], r["perception"], r["radio"], r["variant"], r["seed"]))
    write_csv(out / "roles.csv", rows)
    lines = aggregate(rows)
    write_csv(out / "roles-summary.csv", lines)
    write_plot(out / "roles.png", lines)
    if args.sweep:
        write_sweep_plot(out / "roles-sweep.png", lines, args.sweep[0])
    print(header(args))
    print(format_table(lines))
    print()
    print(format_targets(targets(lines)))
    print(f"\nper-match rows: {out / 'roles.csv'}; table: {out / 'roles-summary.csv'}; plot: {out / 'roles.png'}")
    return 0
