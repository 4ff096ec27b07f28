"""A brain's self-localisation under `localisation = "camera"`: odometry, landmarks, placements.

Pure Python + numpy (no MuJoCo). Each brain period, before the brain perceives:

1. a placement the robot was told of (`Observation.placed`: the referee's,
   at the pose the rules name) resets the particle filter around it;
2. otherwise the walk's command over the last period (`localisation.odometry`)
   moves it — nothing while the robot was down, penalised or standing, or
   while its accelerometer says the trunk did not move with the walk (held:
   `controllers.trunk_motion`); after a fall the cloud is spread (the robot
   does not know how it landed);
3. a new camera frame's landmarks (`perception.landmarks`, through the head's
   pose at capture from the joint readings) weigh it, at the capture time;
4. the estimate (weighted mean) becomes `obs.pose`, and the frame's pose the
   estimate taken back to the capture time, for the ball's estimate.

A robot moved without being told (a scenario's `kidnap`, a robot stood up
where it lay) is found again by the filter's sensor resetting
(`localisation.mcl`).
"""

from __future__ import annotations

import math
import time

import numpy as np

from arena.dimensions import FieldDimensions, world_to_team
from controllers.head import LandmarkGlance
from controllers.trunk_motion import TrunkMotion
from localisation.mcl import MonteCarloLocaliser, PoseEstimate
from localisation.mcl_config import MCLConfig
from localisation.odometry import Odometry
from perception.ball_estimate import camera_in_robot
from perception.landmark_colours import default_landmark_colours
from perception.landmarks import LandmarkDetector

BEACON_LOOK_Z = 0.3  # Metres: where a glance aims on a beacon (between its two bands).
POST_LOOK_Z = 0.15  # Metres: half a goal post's height.


class SelfLocaliser:
    """One robot's landmark detector, odometry and particle filter (see the module docstring).

    Args:
      team: the robot's team (its frame is the filter's).
      dims: the field.
      camera_model: which landmark colour tables to use ("ers7" or "ideal").
      rng: the filter's own random generator.
      think_dt: seconds per brain period.
      active_vision: glance at landmarks when uncertain (`controllers.head.LandmarkGlance`).
      config: the filter's parameters.
      trunk_motion_test: leave the odometry out while the walking trunk does not move (`TrunkMotion`).
      landmark_scan: a lost robot's glance is a whole-pan scan (`LandmarkGlance`'s `scan`).
      landmark_variety_s: a robot whose frames over this many seconds showed landmarks in one
        direction only (spread less than 45°) glances at one that widens it (`LandmarkGlance`'s
        `variety_s`; 0: off).
      augmented_resetting: with the default `config`, turn on its Augmented MCL resetting
        (`MCLConfig.augmented`); a given `config` says for itself.
    """

    def __init__(self, team: str, dims: FieldDimensions, camera_model: str = "ers7",
                 rng: np.random.Generator | None = None, think_dt: float = 0.032, active_vision: bool = True,
                 config: MCLConfig | None = None, trunk_motion_test: bool = True, landmark_scan: bool = False,
                 landmark_variety_s: float = 0.0, augmented_resetting: bool = False):
        self.team = team
        self.detector = LandmarkDetector(default_landmark_colours(camera_model), dims=dims)
        landmarks = {lm.name: world_to_team(team, lm.x, lm.y) for lm in self.detector.map.all()}
        cfg = config or MCLConfig(bounds=(dims.carpet_length / 2, dims.carpet_width / 2),
                                  augmented=augmented_resetting)
        self.mcl = MonteCarloLocaliser(landmarks, cfg, rng)
        self.odometry = Odometry()
        self.think_dt = think_dt
        marks = ([(lm, BEACON_LOOK_Z) for lm in self.detector.map.beacons]
                 + [(lm, POST_LOOK_Z) for lm in self.detector.map.posts])
        looks = [(*landmarks[lm.name], z) for lm, z in marks]
        names = [lm.name for lm, _ in marks]  # In the order of `looks`, by construction.
        self.glancer = LandmarkGlance(looks, scan=landmark_scan, variety_s=landmark_variety_s,
                                      names=names) if active_vision else None
        self.estimate: PoseEstimate = self.mcl.estimate()
        self.last_percepts: list = []
        self.seconds = 0.0  # Wall time in detection and the filter.
        self.cpu_seconds = 0.0  # CPU time of this thread (`time.thread_time`) in them: the benchmark's cost per frame.
        self.frames = 0
        self._last_t: float | None = None
        self._v_start = [0.0, 0.0, 0.0]  # The walk's velocity at the period's start, as floats.
        self._walked = False
        self._was_down = False
        self._camera = None  # (frame, its camera pose in the robot frame) of the last frame searched.
        self.trunk_motion = TrunkMotion(think_dt) if trunk_motion_test else None
        self.held_periods = 0  # Walking periods whose odometry was left out (the trunk did not move).

    def placed_by_hand(self) -> None:
        """The robot was put somewhere (told or not): its walk stopped; the last period's motion is void."""
        self._walked = False
        self._v_start = [0.0, 0.0, 0.0]  # The walk's velocity at the period's start, as floats.
        if self.trunk_motion is not None:
            self.trunk_motion.reset()

    def localise(self, obs, walk, down: bool, cells=None) -> tuple[float, float]:
        """Update from this period's observation; write the estimate into `obs.pose` (and the new
        frame's pose at capture). Returns the estimate's (position std m, heading std rad).

        `cells`: the frame already converted for the colour tables (`perception.colour_table.colour_codes`,
        shared with the ball detector), or None to convert it here."""
        t0, c0 = time.perf_counter(), time.thread_time()
        t = obs.t
        if obs.placed is not None:
            self.mcl.reset(obs.placed)
            self.odometry.clear()
            self._walked = False
        elif self._last_t is not None:
            dt = t - self._last_t
            # The period's mean velocity in plain floats (the same IEEE sums and halvings as numpy's;
            # three numbers do not repay numpy's per-call cost).
            velocity = ([(a + b) / 2 for a, b in zip(self._v_start, walk.velocity.tolist())] if self._walked
                        else [0.0, 0.0, 0.0])
            if self.trunk_motion is not None:
                # The legs stepped and the trunk stayed (held, or caught on something): no motion.
                # Only a period whose odometry would move the robot counts as walking.
                if self.trunk_motion.update(obs.trunk_quat, any(v != 0.0 for v in velocity)):
                    velocity = [0.0, 0.0, 0.0]
                    self.held_periods += 1
            self.mcl.predict(self.odometry.step(self._last_t, velocity, dt))
        if self._was_down and not down:
            self.mcl.spread()  # Up again after a fall: where it lies and faces is less sure.
        self._was_down = down
        self._last_t = t
        self._v_start = walk.velocity.tolist()  # The coming period's walk starts from here.
        frame = obs.frame
        since = (0.0, 0.0, 0.0)
        if frame is not None and not obs.penalised:
            neck_tilt, head_pan, head_nod = frame.joints[12:15]
            camera = camera_in_robot(neck_tilt, head_pan, head_nod, frame.trunk_height, frame.trunk_roll,
                                     frame.trunk_pitch)
            self._camera = (frame, camera)
            # The frame as its camera gave it: an ERS-7 frame's YUV is never turned into RGB whole.
            rgb, yuv = (frame.pixels, None) if frame.space == "rgb" else (None, frame.pixels)
            self.last_percepts = self.detector.detect(rgb, camera, cells, yuv=yuv)
            since = self.odometry.since(frame.t)
            if self.last_percepts:
                self.mcl.update(self.last_percepts, since)
                if self.glancer is not None and self.glancer.variety_s > 0:
                    self.glancer.saw(frame.t, [p.name for p in self.last_percepts])
            self.frames += 1
        self.estimate = est = self.mcl.estimate()
        obs.pose = est.pose
        if frame is not None and frame.pose is None:
            frame.pose = _undo(est.pose, since)
        self.cpu_seconds += time.thread_time() - c0
        self.seconds += time.perf_counter() - t0
        return est.std_xy, est.std_theta

    @property
    def last_frame_t(self) -> float | None:
        """Capture time of the last frame searched for landmarks (`last_percepts` are its), None before one."""
        return self._camera[0].t if self._camera is not None else None

    def camera_for(self, frame):
        """The head camera's pose (robot frame) at `frame`'s capture if this period's landmarks were
        sought in it, else None: the ball's stage reuses it rather than compute it again."""
        return self._camera[1] if self._camera is not None and self._camera[0] is frame else None

    def moved(self, walking: bool) -> None:
        """After the brain decided: whether the coming period walks (else it yields no odometry)."""
        self._walked = walking

    def glance(self, t: float, pose) -> tuple[float, float, float] | None:
        """A landmark to look at now instead of the ball (active vision), or None."""
        if self.glancer is None:
            return None
        return self.glancer.target(t, pose, self.estimate.std_xy, self.estimate.std_theta, self.mcl.evidence)


def _undo(pose, delta) -> tuple[float, float, float]:
    """The pose before a motion `delta` (robot frame at that earlier pose) brought it to `pose`."""
    dx, dy, dth = delta
    th = pose[2] - dth
    c, s = math.cos(th), math.sin(th)
    return (pose[0] - (c * dx - s * dy), pose[1] - (s * dx + c * dy), (th + math.pi) % (2 * math.pi) - math.pi)
