"""Self-localisation figures: pose error in matches, recovery after placements and kidnaps, cost.

Matches under camera perception and camera localisation (4 blue robots, no
opponents: open play as the paper's table 1), seeds S, S+1, …. Every brain
period each robot's estimate (its action's pose) is compared with its true
pose; penalised robots (off the field) are left out. Printed: median and p90
position error (m) and heading error (degrees), the share of robot-periods
within 0.3 m and 15°, with 95 % intervals over the matches (Student t).

Recovery. Every `--kidnap-every` seconds one field player (in turn) is moved
to a seeded place on the field: alternately announced (a referee placement:
the robot is told the pose, as the league's robots knew their kick-off and
penalty positions) and unannounced (a kidnap: a scenario's `kidnap`, found
only by sensor resetting). The recovery time is the game time from the move
until the position error is back within 0.3 m (censored at the next move).

Cost: CPU seconds of the brain's thread (`time.thread_time`: a shared
machine's waits for a core left out, and so is the head cameras' render
thread, which `time.process_time` would count) in landmark detection + the particle filter per robot per camera
frame, the frame's YUV conversion (done once, shared with the ball detector)
beside it, and the ball detector's own per frame in the same run; the wall
time too. The target is checked on landmarks + filter + the whole conversion.

`--plot FILE.png` draws one robot's estimated against true x, y and the error
over time (matplotlib). Targets of issue 14 are printed met / not met.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from switchsim import arg_types
from switchsim.bench import localisation_percepts
from switchsim.bench.localisation_percepts import PerceptCheck

TARGETS = {"median_m": 0.15, "median_deg": 8.0, "p90_m": 0.4, "within": 0.85, "recovery_s": 5.0, "cost_ms": 1.5}
WITHIN_M, WITHIN_DEG = 0.3, 15.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--matches", type=arg_types.positive_int, default=2, help="matches (default 2)")
    parser.add_argument("--minutes", type=arg_types.minutes, default=1.0, help="game minutes per match (default 1)")
    parser.add_argument("--seed", type=arg_types.seed, default=0, help="seed of the first match (default 0)")
    parser.add_argument("--kidnap-every", type=arg_types.positive_float, default=15.0, metavar="S",
                        help="seconds between moves of a field player, alternately announced and not "
                             "(default 15)")
    parser.add_argument("--no-active-vision", action="store_true",
                        help="keep the head on the ball (match.active_vision = false)")
    parser.add_argument("--landmark-scan", action="store_true",
                        help="a lost robot pans its whole reach for landmarks (match.landmark_scan = true)")
    parser.add_argument("--landmark-variety", type=arg_types.non_negative_float, default=None, metavar="S",
                        help="a robot whose frames over S seconds showed landmarks in one direction only (spread "
                             "< 45 degrees) glances at one that widens it (match.landmark_variety_s = S; "
                             "default: the config's)")
    parser.add_argument("--plot", type=arg_types.out_file, metavar="FILE.png", default=None,
                        help="plot robot blue/2's estimate against the truth in the first match")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _wrap(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


def play_one(seed: int, minutes: float, kidnap_every: float, active_vision: bool = True,
             progress: bool = False, landmark_scan: bool = False, landmark_variety_s: float | None = None) -> dict:
    """One match's samples: errors, recoveries and costs (see the module docstring)."""
    from arena.dimensions import world_to_team
    from switchsim import config as cfg
    from switchsim.match import Match

    config = cfg.Config().replace(match={"minutes": minutes, "seed": seed, "perception": "camera",
                                         "localisation": "camera", "active_vision": active_vision,
                                         "landmark_scan": landmark_scan})
    if landmark_variety_s is not None:
        config = config.replace(match={"landmark_variety_s": landmark_variety_s})
    m = Match(config)
    place_rng = np.random.default_rng([seed, 14])  # Its own generator: the match's draws stay as they were.
    rows = []  # (t, robot, position error, heading error)
    moves = []  # [t, robot, announced, recovered_at or None]
    plot = []  # (t, true x, y, est x, y) of blue/2
    state = {"next": kidnap_every, "k": 0}
    percepts = PerceptCheck(m.dims)
    field_players = [i for i, r in enumerate(m.robots) if r.slot.player != 1]

    def on_tick(match):
        t = match.data.time
        percepts.tick(match)
        for i, r in enumerate(match.robots):
            a = match.team.actions[i]
            if a is None or a.pose is None or match.referee.is_penalised(i, t):
                continue
            tx, ty, th = match.sensors.true_pose(match.data, i)
            ex, ey, eh = world_to_team(r.slot.team, *a.pose)
            err = math.hypot(ex - tx, ey - ty)
            rows.append((t, i, err, abs(float(_wrap(eh - th)))))
            for mv in moves:
                if mv[1] == i and mv[3] is None and t > mv[0] and err <= WITHIN_M:
                    mv[3] = t
            if i == 1:
                plot.append((t, tx, ty, ex, ey))
        if t >= state["next"] and field_players:
            i = field_players[state["k"] % len(field_players)]
            announced = state["k"] % 2 == 0
            x, y = place_rng.uniform(-2.2, 2.2), place_rng.uniform(-1.4, 1.4)
            heading = place_rng.uniform(-math.pi, math.pi)
            for mv in moves:  # A new move censors the robot's open one.
                if mv[1] == i and mv[3] is None:
                    mv[3] = math.nan
            match.place_robot(i, x, y, heading, announced=announced)
            percepts.moved(i)
            moves.append([t, i, announced, None])
            state["next"] += kidnap_every
            state["k"] += 1

    try:
        m.play(minutes * 60.0, progress=progress, on_tick=on_tick)
        loc_s = sum(b.localiser.seconds for b in m.brains)
        loc_cpu = sum(b.localiser.cpu_seconds for b in m.brains)
        loc_frames = sum(b.localiser.frames for b in m.brains)
        ball_frames = sum(b.frames_converted for b in m.brains)
        ball_cpu = sum(b.detect_cpu for b in m.brains)
        convert_cpu = sum(b.convert_cpu for b in m.brains)
        resets = sum(b.localiser.mcl.resets for b in m.brains)
        glances = sum(b.localiser.glancer.glances for b in m.brains if b.localiser.glancer is not None)
        variety = sum(b.localiser.glancer.variety_glances for b in m.brains if b.localiser.glancer is not None)
    finally:
        m.close()
    end = minutes * 60.0
    recov = [(announced, (done - t0) if done is not None and not math.isnan(done) else
              (math.inf if done is None else math.nan)) for t0, _, announced, done in moves if t0 < end - 5.0]
    return {"rows": np.array(rows).reshape(-1, 4), "recoveries": recov, "plot": np.array(plot).reshape(-1, 5),
            "loc_ms": 1000 * loc_cpu / max(loc_frames, 1), "loc_wall_ms": 1000 * loc_s / max(loc_frames, 1),
            "convert_ms": 1000 * convert_cpu / max(ball_frames, 1), "ball_ms": 1000 * ball_cpu / max(ball_frames, 1),
            "resets": resets, "glances": glances, "variety_glances": variety,
            "percepts": percepts.array()}


def _ci(values) -> str:
    v = np.asarray(values, dtype=float)
    if len(v) < 2:
        return f"{v.mean():.3f}"
    from scipy import stats

    half = stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / math.sqrt(len(v))
    return f"{v.mean():.3f} ± {half:.3f}"


def _verdict(ok: bool | None) -> str:
    """`None`: nothing was measured (a run with no referee placement cannot meet or miss that target)."""
    return "n/a" if ok is None else "met" if ok else "NOT met"


def _within(rows: np.ndarray) -> np.ndarray:
    """Which rows (robot-periods: ..., position error m, heading error rad) are within `WITHIN_M`
    and `WITHIN_DEG`."""
    return (rows[:, 2] <= WITHIN_M) & (np.degrees(rows[:, 3]) <= WITHIN_DEG)


def run(args: argparse.Namespace) -> int:
    per_match = []
    t0 = time.perf_counter()
    for k in range(args.matches):
        seed = args.seed + k
        r = play_one(seed, args.minutes, args.kidnap_every, not args.no_active_vision, progress=not args.quiet,
                     landmark_scan=args.landmark_scan, landmark_variety_s=args.landmark_variety)
        per_match.append(r)
        e = r["rows"]
        print(f"seed {seed}: {len(e)} robot-periods, median {np.median(e[:, 2]):.3f} m / "
              f"{math.degrees(np.median(e[:, 3])):.1f}°, resets {r['resets']}, glances {r['glances']} "
              f"({r['variety_glances']} for variety), within {_within(e).mean():.1%}",
              flush=True)
    rows = np.concatenate([r["rows"] for r in per_match])
    pos, head = rows[:, 2], np.degrees(rows[:, 3])
    within = _within(rows)
    med_m = [np.median(r["rows"][:, 2]) for r in per_match]
    med_deg = [math.degrees(np.median(r["rows"][:, 3])) for r in per_match]
    p90_m = [np.percentile(r["rows"][:, 2], 90) for r in per_match]
    share = [_within(r["rows"]).mean() for r in per_match]
    print()
    print(f"Self-localisation, camera perception, 4 robots, {args.matches} × {args.minutes:g} min "
          f"(seeds {args.seed}…{args.seed + args.matches - 1}), active vision "
          f"{'off' if args.no_active_vision else 'on'}{', landmark scan' if args.landmark_scan else ''}"
          f"{'' if args.landmark_variety is None else f', landmark variety {args.landmark_variety:g} s'}; "
          f"{len(rows)} robot-periods, "
          f"{time.perf_counter() - t0:.0f} s wall")
    print(f"  position error: median {np.median(pos):.3f} m, p90 {np.percentile(pos, 90):.3f} m "
          f"(per match: median {_ci(med_m)}, p90 {_ci(p90_m)})")
    print(f"  heading error: median {np.median(head):.1f}°, p90 {np.percentile(head, 90):.1f}° "
          f"(per match median {_ci(med_deg)})")
    print(f"  within {WITHIN_M} m and {WITHIN_DEG:g}°: {within.mean():.1%} (per match {_ci(share)})")
    recovery = {}
    for announced, label in ((True, "referee placement (announced)"), (False, "kidnap (not announced)")):
        times = [s for r in per_match for a, s in r["recoveries"] if a == announced and not math.isnan(s)]
        recovery[announced] = times
        if times:
            finite = [s for s in times if math.isfinite(s)]
            print(f"  back within {WITHIN_M} m after a {label}: {len(times)} moves, median "
                  f"{np.median(times):.2f} s, max {max(times):.2f} s, never {len(times) - len(finite)}")
        else:
            print(f"  back within {WITHIN_M} m after a {label}: no moves (longer matches or --kidnap-every)")
    loc_ms = [r["loc_ms"] for r in per_match]
    ball_ms = [r["ball_ms"] for r in per_match]
    convert_ms = [r["convert_ms"] for r in per_match]
    total_ms = [a + b for a, b in zip(loc_ms, convert_ms)]
    print(f"  cost per robot per camera frame, CPU (thread_time): landmarks + filter {_ci(loc_ms)} ms, "
          f"+ the frame's YUV conversion (shared with the ball) {_ci(convert_ms)} ms = {_ci(total_ms)} ms; "
          f"ball detector in the same run {_ci(ball_ms)} ms; landmarks + filter wall "
          f"{_ci([r['loc_wall_ms'] for r in per_match])} ms")
    for line in localisation_percepts.lines(np.concatenate([r["percepts"] for r in per_match])):
        print(line)
    print()
    placed = recovery[True]
    targets = [
        (f"median position error <= {TARGETS['median_m']} m", np.median(pos) <= TARGETS["median_m"]),
        (f"median heading error <= {TARGETS['median_deg']:g}°", np.median(head) <= TARGETS["median_deg"]),
        (f"p90 position error <= {TARGETS['p90_m']} m", np.percentile(pos, 90) <= TARGETS["p90_m"]),
        (f">= {TARGETS['within']:.0%} within {WITHIN_M} m and {WITHIN_DEG:g}°", within.mean() >= TARGETS["within"]),
        (f"back within {WITHIN_M} m <= {TARGETS['recovery_s']:g} s after a referee placement",
         (max(placed) <= TARGETS["recovery_s"]) if placed else None),
        (f"<= {TARGETS['cost_ms']} ms CPU per robot per frame (landmarks, filter, conversion)",
         float(np.mean(total_ms)) <= TARGETS["cost_ms"]),
    ]
    print("Targets (issue 14):")
    for text, ok in targets:
        print(f"  {_verdict(None if ok is None else bool(ok)):>8}  {text}")
    kid = [s for s in recovery[False] if math.isfinite(s)]
    if recovery[False]:
        print(f"  (kidnaps: {len(kid)} of {len(recovery[False])} back within {WITHIN_M} m, "
              f"{sum(1 for s in kid if s <= TARGETS['recovery_s'])} within {TARGETS['recovery_s']:g} s)")
    if args.plot is not None:
        _plot(per_match[0]["plot"], args.plot, args.seed)
        print(f"plot -> {args.plot}")
    return 0


def _plot(samples: np.ndarray, path, seed: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    t = samples[:, 0]
    for ax, k, name in ((axes[0], 1, "x"), (axes[1], 2, "y")):
        ax.plot(t, samples[:, k], label=f"true {name}", color="black", linewidth=1)
        ax.plot(t, samples[:, k + 2], label=f"estimated {name}", color="tab:orange", linewidth=1)
        ax.set_ylabel(f"{name} (m)")
        ax.legend(loc="upper right", fontsize=8)
    axes[2].plot(t, np.hypot(samples[:, 1] - samples[:, 3], samples[:, 2] - samples[:, 4]), color="tab:red",
                 linewidth=1)
    axes[2].axhline(WITHIN_M, color="grey", linestyle="--", linewidth=0.8)
    axes[2].set_ylabel("error (m)")
    axes[2].set_xlabel("game time (s)")
    axes[0].set_title(f"blue/2: estimated against true pose (seed {seed})")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
