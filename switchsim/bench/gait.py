"""`switchsim bench gait`: walking figures of the ERS-7 controllers, printed as a table.

Measures (nothing asserts; each row shows the figure, its target and whether it is met):
- straight-line speeds (forward, backward, left, right) and turn rates, each
  averaged over 10 s of simulated time after a 1 s ramp-up, in the robot's own frame;
- falls during a long walk under seeded random commands;
- go-to-pose: how many of N seeded random targets are reached within 5 cm and 10°;
- striker: from 1 m behind the ball, how many of N seeded trials push it into an
  empty goal within 30 s, in the match's own world (field, ball, goals);
- get-up: N seeded random falls (onto either side, the nose, the tail and the back, in turn,
  each with a random tilt, heading, spin and drop height); a success is standing again within
  5 s of the release, the fall seen through the modelled accelerometer.

The striker trials read the ball's position straight from the simulator, as a
stand-in for perception in this benchmark only; in matches the brain gets its
ball estimate from the camera.

Deterministic: the same --seed gives the same table.
"""

from __future__ import annotations

import argparse
import math
import time

import mujoco
import numpy as np

from arena.dimensions import wrap_angle
from controllers.attitude import tilt_angle
from controllers.skills import GoToPose, SkillInput, Striker
from controllers.walk import STOP, WalkCommand, WalkLimits
from models.ers7 import constants as c
from switchsim.bench.field_sim import FieldSim
from switchsim.bench.harness import RobotSim, add_physics_arguments, physics_from_args
from switchsim.body_sensors import BodySensors
from switchsim import arg_types



def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `switchsim bench gait`."""
    parser.add_argument("--seed", type=arg_types.seed, default=0, help="seed of every random choice (default 0)")
    parser.add_argument("--walk-minutes", type=arg_types.minutes, default=10.0,
                        help="simulated minutes of the random-command walk (default 10)")
    parser.add_argument("--targets", type=arg_types.positive_int, default=20, help="go-to-pose targets (default 20)")
    parser.add_argument("--trials", type=arg_types.positive_int, default=10, help="striker trials (default 10)")
    parser.add_argument("--falls", type=arg_types.positive_int, default=50,
                        help="random falls of the get-up trials, the back included (default 50)")
    parser.add_argument("--speed-seconds", type=arg_types.positive_float, default=10.0,
                        help="seconds each speed is measured over (default 10)")
    add_physics_arguments(parser, "a configuration file whose [physics] section (step, contacts, solver) the "
                                  "robot is simulated with, as in a match (default: the model's own, a 2-ms step)")


def run(args: argparse.Namespace) -> int:
    """Run every measurement and print the table. Returns 0."""
    t_wall = time.perf_counter()
    rows: list[tuple[str, str, str, str]] = []
    physics = physics_from_args(args)  # A bad file or step: ConfigError, exit 2 (the CLI's handler).
    sim = RobotSim(physics=physics)
    limits = sim.walk.limits
    secs = args.speed_seconds
    speed_cases = [
        ("forward speed", WalkCommand(limits.max_forward), 0, 0.30, "m/s", ">= 0.30 (0.45 stretch)"),
        ("backward speed", WalkCommand(-limits.max_backward), 0, -0.15, "m/s", "<= -0.15"),
        ("sideways speed (left)", WalkCommand(0.0, limits.max_sideways), 1, 0.15, "m/s", ">= 0.15"),
        ("sideways speed (right)", WalkCommand(0.0, -limits.max_sideways), 1, -0.15, "m/s", "<= -0.15"),
        ("turn rate (left)", WalkCommand(0.0, 0.0, limits.max_turn), 2, 1.5, "rad/s", ">= 1.5"),
        ("turn rate (right)", WalkCommand(0.0, 0.0, -limits.max_turn), 2, -1.5, "rad/s", "<= -1.5"),
    ]
    for name, cmd, axis, target, unit, target_text in speed_cases:
        v, tilt, falls = measure_velocity(sim, cmd, secs)
        value = v[axis]
        ok = value >= target if target > 0 else value <= target
        rows.append((f"{name}, cmd {cmd.as_array()[axis]:+.2f}", f"{value:+.3f} {unit} (tilt max {tilt:.0f}°, falls {falls})",
                     target_text, _ok(ok and falls == 0)))

    falls, walked, max_tilt = random_walk(sim, args.walk_minutes * 60.0, np.random.default_rng(args.seed))
    rows.append((f"random-command walk, {args.walk_minutes:g} min", f"{falls} falls, {walked:.0f} m walked, tilt max {max_tilt:.0f}°",
                 "0 falls", _ok(falls == 0)))

    reached, worst_d, worst_a, mean_t = go_to_pose_trials(sim, args.targets, np.random.default_rng(args.seed + 1))
    rows.append((f"go-to-pose, {args.targets} random targets", f"{reached}/{args.targets} reached; worst {worst_d * 100:.1f} cm, "
                 f"{math.degrees(worst_a):.1f}°; mean {mean_t:.1f} s", "all within 5 cm, 10°", _ok(reached == args.targets)))

    goals, times = striker_trials(args.trials, np.random.default_rng(args.seed + 2), physics=physics)
    need = math.ceil(0.9 * args.trials)
    t_text = f"; mean {np.mean(times):.1f} s" if times else ""
    rows.append((f"striker, {args.trials} trials from 1 m behind", f"{goals}/{args.trials} goals within 30 s{t_text}",
                 f">= {need}/{args.trials}", _ok(goals >= need)))

    per_kind, up_times = fall_trials(args.falls, np.random.default_rng(args.seed + 3), physics=physics)
    ups = sum(s for s, _ in per_kind.values())
    kinds = ", ".join(f"{kind} {s}/{t}" for kind, (s, t) in per_kind.items())
    t_text = f"; median {np.median(up_times):.1f} s, max {max(up_times):.1f} s" if up_times else ""
    rows.append((f"get-up, {args.falls} random falls ({kinds})",
                 f"{ups}/{args.falls} = {100 * ups / args.falls:.0f} % up within {GETUP_TIMEOUT:g} s{t_text}",
                 ">= 95 %", _ok(ups >= 0.95 * args.falls)))

    _print_table(rows)
    print(f"\nseed {args.seed}; physics {sim.model.opt.timestep * 1000:.0f} ms, control {sim.substeps * sim.model.opt.timestep * 1000:.0f} ms"
          f"{'' if physics is None else ', contacts ' + physics.contacts + ', jacobian ' + physics.jacobian}; "
          f"wall {time.perf_counter() - t_wall:.0f} s")
    print("striker trials read the ball position from the simulator (a stand-in for perception, this benchmark only).")
    return 0


def _ok(flag: bool) -> str:
    return "yes" if flag else "NO"


def _print_table(rows) -> None:
    header = ("measurement", "result", "target", "met")
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(4)]
    line = "  ".join(h.ljust(w) for h, w in zip(header, widths))
    print(line)
    print("  ".join("-" * w for w in widths))
    for r in rows:
        print("  ".join(v.ljust(w) for v, w in zip(r, widths)))


# --- Measurements ---------------------------------------------------------------


def measure_velocity(sim: RobotSim, command: WalkCommand, seconds: float, ramp: float = 1.0):
    """Mean (forward, sideways, turn) velocity in the robot's frame over `seconds` after `ramp`.

    Returns ((vx, vy, omega), max tilt in degrees, falls).
    """
    sim.reset()
    falls0 = sim.getup.fall_count
    sim.run(command, ramp)
    x, y, th = sim.pose
    fwd = side = turn = 0.0
    max_tilt = 0.0
    for _ in range(int(round(seconds / sim.walk.control_dt))):
        sim.tick(command)
        nx, ny, nth = sim.pose
        dx, dy = nx - x, ny - y
        fwd += math.cos(th) * dx + math.sin(th) * dy
        side += -math.sin(th) * dx + math.cos(th) * dy
        turn += wrap_angle(nth - th)
        x, y, th = nx, ny, nth
        max_tilt = max(max_tilt, math.degrees(tilt_angle(sim.quat)))
    return (fwd / seconds, side / seconds, turn / seconds), max_tilt, sim.getup.fall_count - falls0


def random_walk(sim: RobotSim, seconds: float, rng: np.random.Generator):
    """Walk under random commands held 0.5–3 s each (a fifth of them zero). Returns (falls, metres walked, max tilt°)."""
    sim.reset()
    lim: WalkLimits = sim.walk.limits
    falls0 = sim.getup.fall_count
    t_end = sim.time + seconds
    walked = 0.0
    max_tilt = 0.0
    prev = sim.pose
    while sim.time < t_end:
        if rng.random() < 0.2:
            cmd = STOP
        else:
            cmd = WalkCommand(rng.uniform(-lim.max_backward, lim.max_forward),
                              rng.uniform(-lim.max_sideways, lim.max_sideways),
                              rng.uniform(-lim.max_turn, lim.max_turn))
        hold = rng.uniform(0.5, 3.0)
        for _ in range(int(hold / sim.walk.control_dt)):
            sim.tick(cmd)
            pose = sim.pose
            walked += math.hypot(pose[0] - prev[0], pose[1] - prev[1])
            prev = pose
            max_tilt = max(max_tilt, math.degrees(tilt_angle(sim.quat)))
    return sim.getup.fall_count - falls0, walked, max_tilt


def go_to_pose_trials(sim: RobotSim, n: int, rng: np.random.Generator, timeout: float = 20.0):
    """Random targets 0.3–1.5 m away, any heading. Returns (reached, worst distance, worst angle, mean time)."""
    reached = 0
    worst_d = worst_a = 0.0
    times = []
    for _ in range(n):
        sim.reset()
        r, b = rng.uniform(0.3, 1.5), rng.uniform(-math.pi, math.pi)
        skill = GoToPose((r * math.cos(b), r * math.sin(b), rng.uniform(-math.pi, math.pi)))
        t0 = sim.time
        arrived_at = None
        while sim.time - t0 < timeout:
            sim.tick(skill.step(SkillInput(sim.pose, t=sim.time)))
            if skill.arrived and arrived_at is None:
                arrived_at = sim.time - t0
            if arrived_at is not None and sim.time - t0 > arrived_at + 1.0:
                break  # One more second standing: the pose is judged after the robot has stopped.
        d, a = skill.errors(sim.pose)
        worst_d, worst_a = max(worst_d, d), max(worst_a, a)
        if d <= 0.05 and a <= math.radians(10.0) and arrived_at is not None:
            reached += 1
            times.append(arrived_at)
    return reached, worst_d, worst_a, float(np.mean(times)) if times else float("nan")


def striker_trials(n: int, rng: np.random.Generator, timeout: float = 30.0, physics=None):
    """Ball at a random spot, the robot 1 m behind it (away from the goal), heading ±45° off the ball.

    Played in the match's own world (`switchsim.bench.field_sim.FieldSim`: the composed field,
    its ball with the match's friction and rolling resistance, its goals), with the dribbling
    striker (`skills.Striker`, aimed at the goal's interior as in a match); a goal is the
    referee's own test (`arena.goals.goal_scored`). Returns (goals, times to score).
    """
    sim = FieldSim(physics=physics)
    goal_x = sim.dims.half_length
    target = (goal_x + sim.dims.goal_depth / 2, 0.0)  # As `role_skills.StrikerPlay` aims.
    goals = 0
    times = []
    for _ in range(n):
        bx, by = rng.uniform(-0.5, 1.5), rng.uniform(-1.0, 1.0)
        push = math.atan2(-by, goal_x - bx)
        rx, ry = bx - math.cos(push), by - math.sin(push)
        heading = push + rng.uniform(-math.pi / 4, math.pi / 4)
        sim.reset((rx, ry, heading), (bx, by))
        skill = Striker(target=target)
        t0 = sim.time
        while sim.time - t0 < timeout:
            scored = sim.goal()
            if scored is not None:
                if scored == "blue":
                    goals += 1
                    times.append(sim.time - t0)
                break
            ball = sim.ball
            sim.tick(skill.step(SkillInput(sim.pose, (float(ball[0]), float(ball[1])), t=sim.time)))
    return goals, times


FALL_KINDS = ("left side", "right side", "nose", "tail", "back")
# Each kind's tilt axis (trunk frame before the drop) and angle, radians: a random fall jitters both.
_FALL_ROTATIONS = {"left side": ((1, 0, 0), -math.pi / 2), "right side": ((1, 0, 0), math.pi / 2),
                   "nose": ((0, 1, 0), math.pi / 2), "tail": ((0, 1, 0), -math.pi / 2),
                   "back": ((1, 0, 0), math.pi)}
FALL_JITTER = math.radians(30.0)  # Radians: the tilt angle varies by up to this much each way...
FALL_AXIS_JITTER = math.radians(25.0)  # ...and the tilt axis turns about the vertical by up to this much.
FALL_SPIN = 3.0  # rad/s: each component of the trunk's angular velocity at release, at most.
FALL_HEIGHT = (0.15, 0.25)  # Metres: the trunk centre's height at release.
GETUP_TIMEOUT = 5.0  # Seconds from release to standing for a get-up to count.


def random_fall(rng: np.random.Generator, kind: str) -> tuple[np.ndarray, np.ndarray, float]:
    """A seeded random fall of `kind`: (trunk quaternion w x y z, angular velocity rad/s, height m)."""
    axis, angle = _FALL_ROTATIONS[kind]
    angle += rng.uniform(-FALL_JITTER, FALL_JITTER)
    turn = rng.uniform(-FALL_AXIS_JITTER, FALL_AXIS_JITTER)
    ax = np.array([axis[0] * math.cos(turn) - axis[1] * math.sin(turn),
                   axis[0] * math.sin(turn) + axis[1] * math.cos(turn), 0.0])
    tilt = np.r_[math.cos(angle / 2), math.sin(angle / 2) * ax]
    yaw = rng.uniform(-math.pi, math.pi)
    heading = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    quat = np.empty(4)
    mujoco.mju_mulQuat(quat, heading, tilt)
    return quat, rng.uniform(-FALL_SPIN, FALL_SPIN, 3), float(rng.uniform(*FALL_HEIGHT))


def fall_trials(n: int, rng: np.random.Generator, timeout: float = GETUP_TIMEOUT, physics=None):
    """`n` seeded random falls, the kinds in turn (sides, nose, tail, back), each dropped with a
    random tilt, heading, spin and height; the get-up reads the modelled accelerometer
    (`switchsim.body_sensors`), as in a match. Counts a success when the get-up has finished and
    the trunk's true tilt is under 25° within `timeout` s of the release. `physics`: a match's
    `[physics]` settings (None: the model as it is).

    Returns ({kind: (successes, trials)}, times to stand of the successes).
    """
    fall_rng, sensor_rng = rng.spawn(2)
    sim = RobotSim(physics=physics)
    sim.body_sensors = BodySensors(1, sim.walk.control_dt, sensor_rng)
    per_kind = {kind: [0, 0] for kind in FALL_KINDS}
    times = []
    a = sim.model.jnt_qposadr[sim.model.joint(c.FREE_JOINT).id]
    v = sim.model.jnt_dofadr[sim.model.joint(c.FREE_JOINT).id]
    for k in range(n):
        kind = FALL_KINDS[k % len(FALL_KINDS)]
        quat, spin, height = random_fall(fall_rng, kind)
        sim.reset(settle=0.0)
        sim.data.qpos[a + 2] = height
        sim.data.qpos[a + 3:a + 7] = quat
        sim.data.qvel[v + 3:v + 6] = spin
        mujoco.mj_forward(sim.model, sim.data)
        per_kind[kind][1] += 1
        t0 = sim.time
        while sim.time - t0 < timeout:
            sim.tick(STOP)
            if sim.getup.fall_count and sim.getup.state == "upright" and tilt_angle(sim.quat) < math.radians(25.0):
                per_kind[kind][0] += 1
                times.append(sim.time - t0)
                break
    return {kind: tuple(v) for kind, v in per_kind.items()}, times


def main() -> int:
    """Run the benchmark stand-alone: `python -m switchsim.bench.gait`."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_arguments(parser)
    return run(parser.parse_args())


if __name__ == "__main__":
    raise SystemExit(main())
