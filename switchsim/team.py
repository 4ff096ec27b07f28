"""Every robot's thinking in one brain period: radio in, brain, radio out, and the legs of all walkers at once.

The walking robots' joint targets are computed together in one vectorised
pass (`controllers.walk.joint_targets`): the same numbers as one by one,
a fraction of the Python.
"""

from __future__ import annotations

import numpy as np

from arena.dimensions import FieldDimensions, Team, world_to_team
from controllers import brain as brain_lib, walk as walk_lib
from controllers.observation import Observation
from switchsim.body_sensors import ball_estimate_config
from switchsim.hooks import Hook
from switchsim.stopwatch import Stopwatch


def build_brains(config, robots, radio, dims: FieldDimensions,
                 rngs: list | None = None) -> list[brain_lib.Brain]:
    """One brain per robot, each joined to its team's radio channel; blue plays
    `match.coordination`, red `match.opponents`. `rngs`: one generator per robot for its
    particle filter (camera localisation; children of the match's)."""
    mc, brains = config.match, []
    level = mc.localisation_level
    if level == "camera" and (rngs is None or len(rngs) != len(robots)):
        raise ValueError("camera localisation needs one random generator per robot (rngs)")
    for k, r in enumerate(robots):
        radio.join(r.slot.team, r.slot.player)
        strategy = {Team.BLUE: mc.coordination, Team.RED: mc.opponents}[r.slot.team]
        brains.append(brain_lib.Brain(
            r.slot.team, r.slot.player, sum(1 for x in robots if x.slot.team == r.slot.team),
            config.coordination.replace(strategy=strategy), perception=mc.perception, dims=dims,
            control_dt=config.control_dt, motion_frames=mc.motion_frames,
            camera_model=mc.camera_model,
            estimate=ball_estimate_config(mc.body_sensors, mc.pose_noise_xy, mc.pose_noise_heading),
            localisation=level, localisation_rng=rngs[k] if level == "camera" else None,
            active_vision=mc.active_vision,
            trunk_motion_test=mc.trunk_motion_test, landmark_scan=mc.landmark_scan,
            ball_reanchor=mc.ball_reanchor, landmark_variety_s=mc.landmark_variety_s,
            augmented_resetting=mc.augmented_resetting))
    return brains


class TeamThinking(Hook):
    """The brains of a match, thinking together.

    `actions` holds the actions being played: every robot's last (None for a killed robot or
    before its first). `think` decides them for the period about to be played; pipelined
    (`match.physics_thread`), `think_ahead` decides the next period's while this one plays, and
    `advance` makes them the ones played.

    Args:
      robots: the robots' handles, in the match's robot order.
      brains: one `controllers.brain.Brain` per robot.
      radio: the match's radio.
      is_penalised: (robot index, t) -> whether the referee holds it off the field.
      dead: the robots killed by a scenario (read, never written).
      sensors: the match's sensing (camera frames' true ball, the camera dump).
      stats: where camera frames are scored.
      stopwatch: the match's stage timings.
    """

    def __init__(self, robots, brains, radio, is_penalised, dead: set[int], sensors, stats,
                 stopwatch: Stopwatch):
        self.robots, self.brains, self.radio = robots, brains, radio
        self.is_penalised, self.dead, self.sensors, self.stats = is_penalised, dead, sensors, stats
        self.stopwatch = stopwatch
        self.actions: list = [None] * len(robots)
        self._next: list | None = None  # Pipelined: the actions decided for the next period.

    def on_robot_placed(self, i: int) -> None:
        self.brains[i].reset()

    def on_robot_killed(self, i: int) -> None:
        self.actions[i] = None
        slot = self.robots[i].slot
        self.radio.leave(slot.team, slot.player)  # It hears nothing any more: no copies queue up for it.

    def think(self, percepts: list[Observation], t: float, frames: np.ndarray) -> None:
        """Decide the actions of the period about to be played; their servo targets go to `frames`."""
        self._think(percepts, t, frames, self.actions)

    def think_ahead(self, percepts: list[Observation], t: float, frames: np.ndarray) -> None:
        """Decide the next period's actions (robots without a brain keep theirs); targets to `frames`."""
        self._next = list(self.actions)
        self._think(percepts, t, frames, self._next)

    def advance(self) -> None:
        """The actions decided by `think_ahead` are now the ones played."""
        self.actions, self._next = self._next, None

    def _think(self, percepts: list[Observation], t: float, frames: np.ndarray, actions: list) -> None:
        """Every live brain thinks about its percept; its action goes to `actions`, its servo
        targets to `frames` (one row per motion frame)."""
        sw = self.stopwatch
        detect_before = sum(b.detect_seconds for b in self.brains)
        sw.start()
        walking: list[int] = []  # Robots whose joint targets are computed together below.
        for i, (r, brain) in enumerate(zip(self.robots, self.brains)):
            if i in self.dead:
                continue
            obs = percepts[i]
            obs.messages = self.radio.receive(r.slot.team, r.slot.player, t)
            sw.lap("radio")
            obs.penalised = self.is_penalised(i, t)
            action = brain.think(obs)
            sw.lap("brains")
            actions[i] = action
            if obs.frame is not None:
                self._camera_frame(i, brain, obs)
            if action.motion is not None:
                walking.append(i)
            else:
                frames[:, r.ctrl] = action.ctrl
            if action.message is not None and not obs.penalised:
                self.radio.send(action.message, t)
            sw.lap("radio")
        if walking:
            targets = walk_lib.joint_targets([actions[i].motion for i in walking])
            for i, ctrl in zip(walking, targets):
                self.brains[i].finish(actions[i], ctrl)
                frames[:, self.robots[i].ctrl] = ctrl
            sw.lap("brains")
        # The detector timed itself inside `think`; the brains' counters are read, never reset.
        sw.move("brains", "detection", sum(b.detect_seconds for b in self.brains) - detect_before)

    def _camera_frame(self, i: int, brain, obs: Observation) -> None:
        """Score the frame's ball estimate against the truth at its capture time (the frame may
        arrive one brain period late), and keep a sample image if asked to."""
        estimate, error = brain.last_estimate, None
        if estimate is not None:
            true = world_to_team(self.robots[i].slot.team, *self.sensors.frame_ball_truth)
            error = float(np.hypot(estimate.field_xy[0] - true[0], estimate.field_xy[1] - true[1]))
        self.stats.on_camera_frame(error)
        if self.sensors.dump is not None:
            self.sensors.dump.maybe_write(i, obs.frame.t, obs.frame.image, brain.last_detection)
