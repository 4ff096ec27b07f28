"""Who touches whom now: robot pairs in contact and robots touching the ball, from MuJoCo's contacts;
and each robot's drive: what its paws push it with while its legs step.

Read once a tick, before the referee and the stats (both read the same answer,
taken before the referee's placements move anything).
"""

from __future__ import annotations

import mujoco
import numpy as np

WORLD, BALL = -1, -2  # Owners of the geoms that belong to no robot.
STEP_SPEED = 0.5  # rad/s: legs whose joints move faster than this on average are stepping (the trot: ~2–3).


class Contacts:
    """Classifies a match's contacts by owner.

    Args:
      model: the compiled world.
      robots: the robots' handles, in the match's robot order.
    """

    def __init__(self, model: mujoco.MjModel, robots):
        # Owner of every geom: robot index, WORLD, or BALL.
        self.geom_owner = np.full(model.ngeom, WORLD, dtype=int)
        for i, r in enumerate(robots):
            self.geom_owner[list(r.collision_geom_ids)] = i
        self.geom_owner[model.geom_bodyid == model.body("ball").id] = BALL
        # Paw geoms (by their MJCF name) and their robot; every other geom -1.
        self.paw_owner = np.full(model.ngeom, -1, dtype=int)
        for i, r in enumerate(robots):
            for g in r.collision_geom_ids:
                if model.geom(g).name.endswith("_paw"):
                    self.paw_owner[g] = i
        # Each robot's leg joints (the first 12 actuated joints: four legs of three).
        self._leg_qvel = [np.asarray(r.joint_qvel[:12]) for r in robots]
        self.model = model
        self._force = np.zeros(6)

    def now(self, data: mujoco.MjData) -> tuple[set[tuple[int, int]], set[int]]:
        """Robot pairs in contact (i < j) and robots touching the ball, now."""
        n = data.ncon
        if n == 0:
            return set(), set()
        owners = self.geom_owner[data.contact.geom[:n]]  # (n, 2)
        a, b = owners[:, 0], owners[:, 1]
        both = (a >= 0) & (b >= 0) & (a != b)
        pairs = {(int(min(x, y)), int(max(x, y))) for x, y in zip(a[both], b[both])}
        ball = set(int(x) for x in b[(a == BALL) & (b >= 0)]) | set(int(x) for x in a[(b == BALL) & (a >= 0)])
        return pairs, ball

    def drive(self, data: mujoco.MjData) -> np.ndarray:
        """(n, 2) each robot's drive now, world frame, newtons: the horizontal force the world
        (the carpet) exerts on its paws while its legs step; zero for a robot whose legs are still,
        which may be pushed but does not drive."""
        out = np.zeros((len(self._leg_qvel), 2))
        stepping = [float(np.mean(np.abs(data.qvel[q]))) > STEP_SPEED for q in self._leg_qvel]
        n = data.ncon
        if n == 0 or not any(stepping):
            return out
        geoms = data.contact.geom[:n]
        for k in np.flatnonzero((self.paw_owner[geoms[:, 0]] >= 0) ^ (self.paw_owner[geoms[:, 1]] >= 0)):
            g1, g2 = geoms[k]
            if self.geom_owner[g1] != WORLD and self.geom_owner[g2] != WORLD:
                continue  # A paw on a robot or the ball: not the ground.
            i = int(max(self.paw_owner[g1], self.paw_owner[g2]))
            if not stepping[i]:
                continue
            mujoco.mj_contactForce(self.model, data, int(k), self._force)
            # The contact frame's rows: normal (from geom1 to geom2), then the two tangents. The force
            # is geom1's on geom2; the paw's share is that, or its opposite when the paw is geom1.
            world = data.contact.frame[k].reshape(3, 3).T @ self._force[:3]
            out[i] += world[:2] if self.paw_owner[g2] == i else -world[:2]
        return out


class BallTouches:
    """Which robots touched the ball at each physics step of the last period played.

    Read from the ball's contact sensors (`arena.composer.add_ball_touch_sensors`), one row per
    physics step, so a hit of a single step counts: the tick's own look (`Contacts.now`) sees only
    the contacts of one instant a period (one step in 16 by default), and missed about 3 in 4 of
    the 4-step (8-ms) bounces of the hard ball. The stepper fills it; the stats read it (time to
    first touch, possession). Row k is the state at `t0 + k * dt` (MuJoCo computes the sensors at
    the start of each step, before integrating).

    Args:
      sensors: `sensordata` addresses of the ball's contact sensors, one per robot (`World.ball_touch_sensors`).
      dt: the physics timestep (s).
    """

    def __init__(self, sensors, dt: float):
        self.sensors = np.asarray(sensors, dtype=int)
        self.dt = float(dt)
        self.t0 = 0.0
        self.steps = np.zeros((0, len(self.sensors)), dtype=bool)  # (steps, robots): touching then.

    def record(self, t0: float, sensordata: np.ndarray) -> None:
        """The period that began at game time `t0`: `sensordata` (steps, nsensordata), one row per step."""
        self.t0 = float(t0)
        self.steps = sensordata[:, self.sensors] > 0

    def robots(self) -> set[int]:
        """The robots that touched the ball at any step of the period."""
        return set(np.flatnonzero(self.steps.any(axis=0)).tolist())

    def seconds(self, members: np.ndarray) -> float:
        """Seconds of the period in which any robot of the boolean mask `members` touched the ball."""
        if not self.steps.size:
            return 0.0
        return float(np.count_nonzero(self.steps[:, members].any(axis=1))) * self.dt

    def first(self, since: float) -> float | None:
        """Game time of the period's first step at or after `since` at which any robot touched the ball."""
        rows = np.flatnonzero(self.steps.any(axis=1))
        times = self.t0 + rows * self.dt
        times = times[times >= since - 1e-9]
        return float(times[0]) if times.size else None
