"""Physics alone: `mj_step` on the composed field with standing robots, controls held at home; and the
ball's roll-out.

No Python in the loop beyond the call itself: this is the ceiling every match
runs under. Prints steps per second and the real-time factor for each team size,
then how far a ball rolled along the carpet at 0.5, 1 and 2 m/s travels before it
stops: from x = -2.2 m along the field (the figure `[physics] timestep` and `contacts` must leave alone: README,
"Benchmarks"). `--config FILE` / `--timestep` give the world a
match's `[physics]` settings.
"""

from __future__ import annotations

import argparse
import time

import mujoco

from arena import composer
from arena.dimensions import BALL_RADIUS
from switchsim import arg_types
from switchsim.bench.harness import add_physics_arguments, config_from_args

ROLL_SPEEDS = (0.5, 1.0, 1.3)  # m/s: a slow pass to a firm one that still stops on the carpet.
_ROLL_START_X = -2.2  # Metres: near the blue goal line, rolling +x (4.9 m of carpet ahead).
_ROLL_SECONDS = 12.0  # Long enough for the fastest ball to stop (about 9 s).
_STOPPED = 0.005  # m/s: slower than this counts as stopped.


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seconds", type=arg_types.positive_float, default=10.0,
                        help="game seconds simulated per row (default 10)")
    parser.add_argument("--robots", type=arg_types.int_range(1, 8), nargs="+", default=[4, 8],
                        help="total robots per row, 1-8, blue first (default 4 8)")
    add_physics_arguments(parser, "a configuration file whose [physics] section the world is stepped with "
                                  "(default: every key at its default)")


def _world(blue: int, red: int, physics=None) -> composer.World:
    from switchsim.config import PhysicsConfig, physics_options

    physics = physics or PhysicsConfig()
    world = composer.compose(blue=blue, red=red, contacts=physics.contacts)
    composer.set_physics_options(world.model, **physics_options(physics))
    return world


def measure(blue: int, red: int, seconds: float, physics=None) -> tuple[float, float]:
    """(steps per wall second, real-time factor) of `seconds` of physics with blue+red standing robots,
    under `physics` (a `switchsim.config.PhysicsConfig`; None: the defaults)."""
    world = _world(blue, red, physics)
    model, data = world.model, mujoco.MjData(world.model)
    world.reset_to_kickoff(data)
    n = int(seconds / model.opt.timestep)
    for _ in range(200):  # Warm up: settle contacts, fill caches.
        mujoco.mj_step(model, data)
    start = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(model, data)
    wall = time.perf_counter() - start
    return n / wall, n * model.opt.timestep / wall


def ball_rollout(speed: float, physics=None) -> tuple[float, float]:
    """(metres travelled, seconds to stop) of a ball started rolling without slipping at `speed` m/s
    along +x from x = -2.2 m on the empty field's long axis, under `physics` (None: the defaults)."""
    world = _world(0, 0, physics)
    model, data = world.model, mujoco.MjData(world.model)
    world.reset_to_kickoff(data)
    world.place_ball(data, _ROLL_START_X, 0.0)
    adr, q = world.ball_qvel, world.ball_qpos
    data.qvel[adr] = speed
    data.qvel[adr + 4] = speed / BALL_RADIUS  # Rolling: spin about +y.
    x0, stopped_at = float(data.qpos[q]), None
    for _ in range(int(round(_ROLL_SECONDS / model.opt.timestep))):
        mujoco.mj_step(model, data)
        if stopped_at is None and abs(data.qvel[adr]) < _STOPPED:
            stopped_at = float(data.time)
    return float(data.qpos[q]) - x0, (stopped_at if stopped_at is not None else float("inf"))


def run(args: argparse.Namespace) -> int:
    physics = config_from_args(args).physics
    print(f"physics: step {physics.timestep * 1000:g} ms, contacts {physics.contacts}, jacobian {physics.jacobian}, "
          f"cone {physics.cone}, solver iterations {physics.solver_iterations}/{physics.ls_iterations}, "
          f"tolerance {physics.tolerance:g}")
    print(f"{'robots':>8} {'steps/s':>10} {'real-time factor':>17}")
    for total in args.robots:
        blue, red = min(total, 4), max(0, total - 4)
        steps, rtf = measure(blue, red, args.seconds, physics)
        print(f"{total:>8} {steps:>10.0f} {rtf:>16.1f}x")
    print(f"\n{'ball speed':>10} {'roll-out':>9} {'stops after':>12}")
    for speed in ROLL_SPEEDS:
        metres, seconds = ball_rollout(speed, physics)
        print(f"{speed:>7.1f} m/s {metres:>7.3f} m {seconds:>10.2f} s")
    return 0
