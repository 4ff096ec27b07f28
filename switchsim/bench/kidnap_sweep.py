"""A synthetic kidnap sweep for the particle filter's resetting constants (no simulator, numpy only).

    python -m switchsim.bench.kidnap_sweep [--seeds 4] [--seconds 120]
    python -m switchsim.bench.kidnap_sweep --match 1 [--match-seed 0]   # reset_ratio, camera matches

Why synthetic: a camera match costs ~1.2 CPU-minutes and has one kidnap a minute; this costs
a few CPU-seconds per setting. It is the sweep that chose `MCLConfig.alpha_slow` and `alpha_fast`
(docs/localisation.md, "Kidnap recovery (session 11)"); the matches then check the choice.

The robot: random waypoints on the field at 0.2 m/s (turning at up to 1 rad/s), brain periods of
32 ms. The odometry tells the filter the commanded motion; the true motion is it with 15 % noise
in each component (the filter's own trans/rot noise). The head pans ±1.2 rad in a 3-s
sinusoid and half the periods look at the ball instead (no landmark); the camera sees
±0.5 rad about its pan (the ERS-7's ~57° field of view). Each landmark in view gives a bearing
(σ 2°) and, 4 times in 5, a distance (σ 8 % of it); 0.3 % of percepts are misreads (the
measured post rate after session 11: 0.2-0.4 %), named right but at a random bearing. Every
`kidnap_every` s the robot is carried to a uniform pose on the field, unannounced.

Printed per setting: kidnap recovery (back within 0.3 m and 15°) median / max / lost (not back
within `kidnap_every` s), the share of periods within 0.3 m and 15° outside the first
`kidnap_every` s after a kidnap ("tracking"), and resets per minute while tracking.
"""

from __future__ import annotations

import argparse
import dataclasses
import math

import numpy as np

from localisation.mcl import MonteCarloLocaliser
from localisation.mcl_config import MCLConfig
from perception.landmarks import LandmarkPercept, landmark_map
from switchsim import arg_types

DT = 0.032
HALF = (2.7, 1.8)  # Where the robot walks: inside the field lines (metres).


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def _percepts(pose, pan, landmarks, rng, misread=0.003):
    out = []
    for name, (x, y) in landmarks.items():
        bearing = _wrap(math.atan2(y - pose[1], x - pose[0]) - pose[2])
        if abs(_wrap(bearing - pan)) > 0.5:
            continue
        d = math.hypot(x - pose[0], y - pose[1])
        if rng.random() < misread:
            bearing = rng.uniform(-math.pi, math.pi)
        seen_d = d * (1.0 + rng.normal(0.0, 0.08)) if rng.random() < 0.8 else None
        out.append(LandmarkPercept(name, bearing + rng.normal(0.0, math.radians(2.0)), math.radians(3.0),
                                   seen_d, None if seen_d is None else 0.1 * d, 0.0, 0.0, False))
    return out


def run(config: MCLConfig, seed: int, seconds: float, kidnap_every: float = 15.0) -> dict:
    rng = np.random.default_rng([seed, 1])
    landmarks = {lm.name: (lm.x, lm.y) for lm in landmark_map().all()}
    pose = [0.0, 0.0, 0.0]
    mcl = MonteCarloLocaliser(landmarks, config, np.random.default_rng([seed, 2]), start=tuple(pose))
    goal = (rng.uniform(-HALF[0], HALF[0]), rng.uniform(-HALF[1], HALF[1]))
    kidnapped_at, recoveries, tracking, resets_tracking = None, [], [], 0
    steps = int(seconds / DT)
    for k in range(steps):
        t = k * DT
        if k and k % int(kidnap_every / DT) == 0:
            if kidnapped_at is not None:
                recoveries.append(math.inf)
            pose = [rng.uniform(-HALF[0], HALF[0]), rng.uniform(-HALF[1], HALF[1]), rng.uniform(-math.pi, math.pi)]
            kidnapped_at = t
        # Walk towards the waypoint.
        dx, dy = goal[0] - pose[0], goal[1] - pose[1]
        if math.hypot(dx, dy) < 0.2:
            goal = (rng.uniform(-HALF[0], HALF[0]), rng.uniform(-HALF[1], HALF[1]))
        turn = max(-1.0, min(1.0, 2.0 * _wrap(math.atan2(dy, dx) - pose[2]))) * DT
        fwd = 0.2 * DT if abs(_wrap(math.atan2(dy, dx) - pose[2])) < 0.8 else 0.0
        mcl.predict((fwd, 0.0, turn))
        tf, tt = fwd * (1 + rng.normal(0, 0.15)), turn * (1 + rng.normal(0, 0.15)) + rng.normal(0, 0.02)
        pose[0] += math.cos(pose[2]) * tf
        pose[1] += math.sin(pose[2]) * tf
        pose[2] = _wrap(pose[2] + tt)
        r0 = mcl.resets
        if rng.random() < 0.5:
            seen = _percepts(pose, 1.2 * math.sin(2 * math.pi * t / 3.0), landmarks, rng)
            if seen:
                mcl.update(seen)
        est = mcl.estimate().pose
        ok = math.hypot(est[0] - pose[0], est[1] - pose[1]) <= 0.3 and abs(_wrap(est[2] - pose[2])) <= math.radians(15)
        if kidnapped_at is not None and ok:
            recoveries.append(t - kidnapped_at)
            kidnapped_at = None
        if kidnapped_at is None:
            tracking.append(ok)
            resets_tracking += mcl.resets - r0
    if kidnapped_at is not None and seconds - kidnapped_at > 5.0:
        recoveries.append(math.inf)
    return {"recoveries": recoveries, "tracking": tracking, "resets": resets_tracking}


def sweep(settings, seeds: int, seconds: float) -> list[tuple[dict, dict]]:
    out = []
    for changes in settings:
        config = MCLConfig(**{"augmented": True, **changes})  # Augmented resetting on unless a row says.
        rec, track, resets = [], [], 0
        for s in range(seeds):
            r = run(config, s, seconds)
            rec += r["recoveries"]
            track += r["tracking"]
            resets += r["resets"]
        rec = np.array(rec)
        done = rec[np.isfinite(rec)]
        out.append((changes, {"median": float(np.median(rec)) if len(rec) else math.nan,
                              "max_found": float(done.max()) if len(done) else math.nan,
                              "lost": int((~np.isfinite(rec)).sum()), "kidnaps": len(rec),
                              "within": float(np.mean(track)),
                              "resets_per_min": resets / (len(track) * DT / 60.0)}))
    return out


def match_sweep(settings, seed: int, minutes: float) -> None:
    """The same settings in camera matches (`switchsim bench localisation`'s default run, its kidnaps
    every 15 s). The match builds each robot's `MCLConfig` in `controllers.localiser`; the sweep
    gives that module a class with the setting's defaults (and restores it)."""
    import functools

    from controllers import localiser
    from switchsim.bench.localisation import WITHIN_DEG, play_one

    print(f"camera match, seed {seed}, {minutes:g} min, kidnaps every 15 s")
    for changes in settings:
        localiser.MCLConfig = functools.partial(MCLConfig, **{"augmented": True, **changes})
        try:
            r = play_one(seed, minutes, 15.0)
        finally:
            localiser.MCLConfig = MCLConfig
        rows = r["rows"]
        within = np.mean((rows[:, 2] <= 0.3) & (np.degrees(rows[:, 3]) <= WITHIN_DEG))
        kid = [f"{s:.2f}" for a, s in r["recoveries"] if not a]
        label = ", ".join(f"{k}={v}" for k, v in changes.items())
        print(f"{label:<40} within {100 * within:.1f} %, p90 {np.percentile(rows[:, 2], 90):.3f} m, "
              f"kidnap recovery {kid} s, resets {r['resets']}", flush=True)


def _setting(parser, text: str) -> dict:
    """`--set`'s "name=value,...": MCLConfig's numeric fields, checked by MCLConfig itself."""
    out = {}
    for kv in text.split(","):
        name, _, value = kv.partition("=")
        field = MCLConfig.__dataclass_fields__.get(name.strip())
        if field is None or field.type not in ("float", "int"):
            parser.error(f"--set: {name.strip()!r} is not a numeric MCLConfig field (in {text!r})")
        try:
            out[name.strip()] = (int if field.type == "int" else float)(value)
        except ValueError:
            parser.error(f"--set: {name.strip()} needs a number, got {value!r}")
    try:
        MCLConfig(**out)
    except ValueError as exc:
        parser.error(f"--set {text!r}: {exc}")
    return out


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=arg_types.positive_int, default=4, help="synthetic runs per setting")
    parser.add_argument("--seconds", type=arg_types.seconds, default=120.0, help="length of each synthetic run")
    parser.add_argument("--match", type=arg_types.minutes, metavar="MINUTES", default=None,
                        help="instead: the reset_ratio sweep in one camera match of MINUTES (seed --match-seed)")
    parser.add_argument("--match-seed", type=arg_types.seed, default=0)
    parser.add_argument("--set", action="append", default=None, metavar="NAME=VALUE,...",
                        help="with --match: one setting to play (repeatable), e.g. alpha_slow=0.003,reset_ratio=0.7")
    args = parser.parse_args(argv)
    if args.match is not None:
        settings = ([{"reset_ratio": r} for r in (0.3, 0.5, 0.7)] if not args.set else
                    [_setting(parser, one) for one in args.set])
        match_sweep(settings, args.match_seed, args.match)
        return
    settings = [{"augmented": False}]
    settings += [{"alpha_slow": s, "alpha_fast": f, "reset_ratio": 1.0}
                 for f in (0.05, 0.1, 0.2, 0.4) for s in (0.002, 0.01, 0.03) if s < f]
    print(f"synthetic kidnaps every 15 s, {args.seeds} seeds x {args.seconds:.0f} s")
    print(f"{'setting':<36} {'kidnaps':>7} {'median s':>8} {'max s':>6} {'lost':>4} {'tracking':>8} {'resets/min':>10}")
    for changes, r in sweep(settings, args.seeds, args.seconds):
        label = ", ".join(f"{k}={v}" for k, v in changes.items())
        print(f"{label:<36} {r['kidnaps']:>7} {r['median']:>8.2f} {r['max_found']:>6.2f} {r['lost']:>4} "
              f"{r['within']:>8.3f} {r['resets_per_min']:>10.0f}")


if __name__ == "__main__":
    main()
