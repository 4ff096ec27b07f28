"""The world a match's parts act on: the MuJoCo model and data, the composed robots, the clock, the score.

Parts of the loop (the referee, a scenario, the stats, the stepper, the team)
are given the `Pitch`, never the `Match`, so none of them imports the match.
The pitch also holds the only teleports besides a scenario's hold: placing the
ball and standing a robot somewhere, by the rules (the referee) or by a script
(a scenario). Each placement tells every hook (`switchsim.hooks.Hook`), so the
parts that keep state about it (a brain's walk, the frames about to be played,
the referee's rest clock, the stats' first-touch clock) hear of it.
"""

from __future__ import annotations

from typing import Callable, Collection

import mujoco
import numpy as np

from arena import composer
from arena.dimensions import BALL_RADIUS, FieldDimensions, Team
from switchsim import outputs
from switchsim.contacts import BallTouches, Contacts
from switchsim.hooks import Hooks
from switchsim.stats import robot_name


class Pitch:
    """One match's world and its teleports.

    Args:
      world: the composed world (`arena.composer.compose`).
      data: its MuJoCo data.
      dims: the field.
      events: where events go.
      hooks: the match's hooks, told of every placement (shared with the match, not copied).
      true_pose: (data, robot index) -> the robot's true (x, y, heading), world frame.
      fallen: whether each robot is fallen, as the sensing last found (a list it updates in place).
    """

    def __init__(self, world: composer.World, data: mujoco.MjData, dims: FieldDimensions,
                 events: outputs.EventLog, hooks: Hooks,
                 true_pose: Callable[[mujoco.MjData, int], tuple[float, float, float]], fallen: list[bool]):
        self.world, self.model, self.data, self.dims = world, world.model, data, dims
        self.robots = [world.indices[s] for s in world.robots]
        self.names = [robot_name(r) for r in self.robots]
        self.events = events
        self.hooks = hooks
        self.true_pose = true_pose
        self.score = dict.fromkeys(Team, 0)
        self.dead: set[int] = set()  # Killed by a scenario: no brain, no messages.
        self._contacts = Contacts(self.model, self.robots)
        # What the truth says this tick, as `look()` last found it (the referee and the stats share it):
        self.contacts: tuple[set[tuple[int, int]], set[int]] = (set(), set())  # Robot pairs, robots on the ball.
        self.drive = np.zeros((len(self.robots), 2))  # Each robot's drive (N, world frame): `Contacts.drive`.
        # Every physics step's ball touches in the period just played (the stepper fills it; the stats
        # read it): a short hit that `contacts` (one instant a period) misses is here.
        self.touches = BallTouches(world.ball_touch_sensors, self.model.opt.timestep)
        self.fallen = fallen
        self.ended = False  # A scenario's `end`: the match plays no further tick.
        # Placements a robot is told of (the referee's, at poses the rules name), world frame, until
        # the sensing hands them to the brains (`switchsim.sensing.Sensing.placements`).
        self.announced: dict[int, tuple[float, float, float]] = {}
        self._scratch: mujoco.MjData | None = None  # For `occupied`'s kinematics, made on first use.

    def look(self) -> None:
        """Take this tick's truth: who touches whom now, and each robot's drive (before any placement
        moves anything). The drive is read only while two robots touch (the referee's pushing rule)."""
        self.contacts = self._contacts.now(self.data)
        if self.contacts[0]:
            self.drive = self._contacts.drive(self.data)
        elif self.drive.any():
            self.drive = np.zeros_like(self.drive)

    @property
    def t(self) -> float:
        """Game seconds now."""
        return self.data.time

    def ball(self) -> np.ndarray:
        """The ball's centre (x, y, z), world frame: a view of the data, not a copy."""
        a = self.world.ball_qpos
        return self.data.qpos[a:a + 3]

    def trunk_xy(self) -> np.ndarray:
        """(n, 2) trunk centres, world frame (a copy)."""
        return self.data.xpos[[r.trunk_body_id for r in self.robots], :2]

    def trunk_velocity_xy(self) -> np.ndarray:
        """(n, 2) trunk velocities, world frame (a copy)."""
        qvel = self.data.qvel
        return np.array([qvel[r.root_qvel:r.root_qvel + 2] for r in self.robots]).reshape(-1, 2)

    def occupied(self, exclude: int) -> list[tuple[float, float, float]]:
        """What a robot put down now must keep clear of: discs (x, y, radius), world frame, one for
        the bounding sphere of every collision geom of every robot but `exclude` (standing, walking,
        fallen or off the field, as they are now) and one for the ball.

        The positions come from a kinematics pass on a scratch copy of the positions, so robots
        placed earlier in this tick are where they were put, and the live data is not touched."""
        model = self.model
        if self._scratch is None:
            self._scratch = mujoco.MjData(model)
        scratch = self._scratch
        scratch.qpos[:] = self.data.qpos
        mujoco.mj_kinematics(model, scratch)
        discs = []
        for k, r in enumerate(self.robots):
            if k != exclude:
                discs.extend(r.collision_discs(model, scratch))
        bx, by = self.ball()[:2]
        discs.append((float(bx), float(by), BALL_RADIUS))
        return discs

    # --- The teleports ---------------------------------------------------------------------------

    def place_ball(self, x: float, y: float) -> None:
        """Put the ball at rest at (x, y) on the carpet (world frame)."""
        self.world.place_ball(self.data, x, y)
        self.hooks.on_ball_placed()

    def place_robot(self, i: int, x: float, y: float, heading: float, announced: bool = True) -> None:
        """Stand robot i at (x, y, heading) (world frame) in its home posture, at rest.

        `announced`: the robot is told where it was put, as a league robot knew its kick-off,
        penalty and return positions from the rules (docs/localisation.md); False for a kidnap
        (`bench localisation`)."""
        self.world.place_robot(self.data, self.robots[i].slot, (x, y, heading))
        if announced:
            self.announced[i] = (float(x), float(y), float(heading))
        else:
            self.announced.pop(i, None)
        self.hooks.on_robot_placed(i)

    def kill(self, i: int) -> None:
        """Robot i stops for good: no brain, no messages; its servos hold the standing pose."""
        self.dead.add(i)
        self.data.ctrl[self.robots[i].ctrl] = self.world.home.ctrl
        self.hooks.on_robot_killed(i)

    def kickoff(self, off_field: Collection[int] = ()) -> None:
        """Every robot to its kick-off pose and the ball to the centre spot.

        `off_field`: robots serving a penalty. They stay where they wait, off the field, and
        come back when their time is up (`switchsim.decisions.Unpenalise`); the others keep the
        kick-off poses they have in a full team."""
        index = {r.slot: k for k, r in enumerate(self.robots)}
        for slot, pose in composer.kickoff_placements(list(index), self.dims).items():
            if index[slot] not in off_field:
                self.place_robot(index[slot], *pose)
        self.place_ball(0.0, 0.0)
        mujoco.mj_forward(self.model, self.data)
        self.hooks.on_kickoff(self.data.time)
        self.events.add(self.data.time, "kickoff")

    # --- The referee's moments -------------------------------------------------------------------

    def goal(self, t: float, team: str) -> None:
        """`team` scored at t (the ball is still where it went in)."""
        self.score[team] += 1
        self.hooks.on_goal(t, team)

    def ball_to_centre(self, t: float) -> None:
        """The ball back to the centre spot, the robots where they are (after a goal, `paper` rules)."""
        self.place_ball(0.0, 0.0)
        self.hooks.on_kickoff(t)
        self.events.add(t, "ball_to_centre")

    def restart(self, t: float, x: float, y: float) -> None:
        """An out or stuck ball put back into play at (x, y)."""
        self.place_ball(x, y)
        self.hooks.on_restart(t)

    def end(self) -> None:
        """No further tick is played (a scenario's `end`)."""
        self.ended = True
