"""Head control: track a point on the field, or scan for the ball.

Pure Python. Both classes return the 3 head joint targets (neck_tilt, head_pan,
head_nod), radians, clipped to the joints' ranges, for `OmniWalk.step(head=...)`.

The geometry is a simplification of the ERS-7 neck: the pan points the head
at the target's bearing, and the neck tilt (with the nod held at zero) lowers
the camera's line of sight by the target's elevation angle seen from a camera
`CAMERA_HEIGHT` above the floor.
"""

from __future__ import annotations

import math

import numpy as np

from arena.dimensions import wrap_angle
from controllers.walk import CONTROL_DT, HEAD_LOWER, HEAD_UPPER

CAMERA_HEIGHT = 0.23  # Metres: camera above the floor when standing with the neck upright (approximate).
_LOWER, _UPPER = HEAD_LOWER, HEAD_UPPER  # The head joints' limits (controllers.walk, from the compiled MJCF).


def clip_head(angles) -> np.ndarray:
    """Clip (neck_tilt, head_pan, head_nod) to the joint ranges."""
    # np.minimum/np.maximum rather than np.clip: cheaper on three numbers, every brain step.
    return np.minimum(np.maximum(np.asarray(angles, dtype=float), _LOWER), _UPPER)


class HeadTracker:
    """Point the camera at a team-frame point (x, y, z) from the robot's pose.

    Args:
        max_rate: rad/s limit on each joint's target change (smooth tracking).
        control_dt: seconds between calls.
    """

    def __init__(self, max_rate: float = 4.0, control_dt: float = CONTROL_DT):
        self.max_rate = max_rate
        self.control_dt = control_dt
        self.angles = np.zeros(3)

    @staticmethod
    def aim(pose: tuple[float, float, float], point: tuple[float, ...]) -> np.ndarray:
        """The head angles that look at `point` (x, y[, z]) from `pose` (x, y, heading)."""
        dx, dy = point[0] - pose[0], point[1] - pose[1]
        z = point[2] if len(point) > 2 else 0.042  # Default: a ball's centre.
        pan = wrap_angle(math.atan2(dy, dx) - pose[2])
        elevation = math.atan2(CAMERA_HEIGHT - z, max(math.hypot(dx, dy), 1e-3))
        # All of the elevation on the neck tilt (nod held at zero): simple, and
        # the camera's roll under a panned head stays small at these angles.
        return clip_head((-elevation, pan, 0.0))

    def step(self, pose: tuple[float, float, float], point: tuple[float, ...]) -> np.ndarray:
        goal = self.aim(pose, point)
        limit = self.max_rate * self.control_dt
        self.angles = clip_head(self.angles + np.minimum(np.maximum(goal - self.angles, -limit), limit))
        return self.angles.copy()


class HeadScan:
    """Sweep the head left and right, alternately looking near and far.

    The pan follows a triangle wave over ±`pan_amplitude` with `period` seconds
    per full sweep; each half sweep switches between a near and a far tilt.

    Args:
        period: seconds for a left-right-left sweep.
        pan_amplitude: radians.
        near_tilt, far_tilt: neck tilt angles, radians (negative looks down).
        control_dt: seconds between calls.
        start: where in the sweep it starts (and restarts after `reset`), as a
            fraction of `period`: 0 is far and full right; 0.75 is near and straight
            ahead, where a ball that was just put down or lost in front most likely is.
    """

    def __init__(self, period: float = 3.0, pan_amplitude: float = math.radians(80.0),
                 near_tilt: float = math.radians(-45.0), far_tilt: float = math.radians(-10.0),
                 control_dt: float = CONTROL_DT, start: float = 0.0):
        if period <= 0:
            raise ValueError(f"period={period!r} must be positive")
        self.period = period
        self.pan_amplitude = pan_amplitude
        self.near_tilt = near_tilt
        self.far_tilt = far_tilt
        self.control_dt = control_dt
        self.start = start
        self.t = start * period

    def reset(self) -> None:
        self.t = self.start * self.period

    def step(self) -> np.ndarray:
        self.t += self.control_dt
        u = (self.t / self.period) % 1.0
        tri = 4 * u - 1 if u < 0.5 else 3 - 4 * u  # -1 → 1 → -1 over one period.
        half = int(2 * self.t / self.period) % 2
        tilt = self.far_tilt if half == 0 else self.near_tilt
        return clip_head((tilt, self.pan_amplitude * tri, 0.0))


class LandmarkGlance:
    """Active vision for self-localisation: when to look at a landmark instead of the ball.

    While the pose estimate is uncertain (position std above `std_xy` or heading std above
    `std_theta`), or the filter's evidence (how well the cloud explains the landmarks seen,
    `localisation.mcl`) is below `lost_evidence` (a robot carried away is sure and wrong: its std
    stays small), the head glances at the landmark nearest the
    robot's heading that the pan can reach for `glance_s`, sweeping `sweep` radians either side
    of it (the estimate that picked it may be wrong by that much), then goes back to the ball for
    at least `interval_s` before the next glance. The brain asks for glances while it tracks the
    ball and while it searches for it: the search's scan looks low, at the carpet, and in a match
    (seed 1) showed a landmark in only 7-14 % of frames to a robot that had lost itself.

    With `scan` on, a robot that is lost (position std above `scan_std_xy`, heading std above
    `scan_std_theta`, or evidence below `scan_evidence`) does not aim at one landmark: the
    estimate that would pick it is wrong by more than the sweep. It scans instead: the pan runs the whole reach, from one side
    to the other (alternately), level with the beacons, over `scan_s`, at most once every
    `scan_interval_s`. In a seed-1 match the tail was strikers at the opponent's goal line (x >
    2.2 m) facing the goal: the beacons behind them, the goal's posts 55-85 degrees to the side;
    aimed glances from a heading 30-50 degrees off saw a landmark in 0-1 frames of 15 for 30 s.

    Args:
      landmarks: [(x, y, z)] points to look at, team frame (a beacon's bands, a post's middle).
      std_xy, std_theta: the uncertainty that calls for a glance, metres and radians.
      lost_evidence: an evidence below this calls for a glance too (the filter's sensor resetting
        starts at 0.15; in a match a localised robot's evidence runs 0.25-0.8).
      glance_s: seconds of one glance.
      interval_s: least seconds from the start of one glance to the start of the next.
      max_pan: radians: only landmarks within this of the heading (the head pan's reach).
      sweep: radians either side of the landmark's direction the glance sweeps (one sine period).
      scan_std_xy, scan_std_theta, scan_evidence: the uncertainty (m, rad) or evidence that makes a
        glance a scan.
      scan_s: seconds of one scan (pan over 2 × `max_pan`: about 2.5 rad/s, under the head
        tracker's 4 rad/s).
      scan_interval_s: least seconds from the start of one scan to the start of the next glance.
      scan_range, scan_z: the scan looks at a point this far (m) and this high (m, a beacon's middle).
      variety_s: seconds; when above 0, a robot whose frames over the last `variety_s` seconds
        showed landmarks within less than `variety_angle` of one another (seen from its estimated
        pose; one landmark, or none, counts as 0) glances too, sure or not, at a landmark in another
        direction (`saw` tells it what the frames showed; `names` names `landmarks`). Landmarks in
        one direction only (one beacon; one goal's two posts, 10-25 degrees apart from midfield)
        fix the pose only up to a sideways offset traded against the heading: a cloud 0.45 m off
        with a heading 9 degrees off explains both posts of a goal 3 m ahead with evidence 0.8.
        Resampled on that, the cloud is sure and wrong, and no glance fires: in open play (seeds 0
        and 1, 2 minutes) such spells, 10-47 s long, were most of the time lost
        (docs/localisation.md, "The second minute (session 10)"). 0 (the default) leaves it off.
      variety_angle: radians: the least spread of the recent landmarks' directions that is enough.
      names: the landmark names, in the order of `landmarks` (needed with `variety_s`).
      scan: whether a lost robot scans at all (off by default: a lost robot aims glances as an
        unsure one does). Measured (docs/localisation.md, "The scan and held robots"): in open play the scan took
        seed 1's p90 position error from 2.74 to 0.275 m, but held robots (lost because their
        odometry drifts while their legs walk) scanned 1.2 s in every 3, and with seed 0 one ball
        placement in three never reached the nearest robot (0.74 s mean, 1.6 s worst without it).
        A rule that a robot with its ball within 0.5 m does not scan was worse on both: handover
        2.5 s mean, 5.2 s worst; seed 1's p90 0.84 m.
    """

    def __init__(self, landmarks, std_xy: float = 0.15, std_theta: float = 0.15, glance_s: float = 0.8,
                 interval_s: float = 2.0, max_pan: float = math.radians(85.0), sweep: float = 0.35,
                 lost_evidence: float = 0.2, scan_std_xy: float = 0.4, scan_std_theta: float = 0.35,
                 scan_evidence: float = 0.17, scan_s: float = 1.2, scan_interval_s: float = 3.0,
                 scan_range: float = 2.0, scan_z: float = 0.3, scan: bool = False, variety_s: float = 0.0,
                 variety_angle: float = math.radians(45.0), names=None):
        if not (math.isfinite(variety_s) and variety_s >= 0):
            raise ValueError(f"variety_s must be zero or positive seconds, got {variety_s!r}")
        if not (math.isfinite(variety_angle) and 0 < variety_angle <= math.pi):
            raise ValueError(f"variety_angle must be in (0, pi] radians, got {variety_angle!r}")
        if names is not None and len(names) != len(landmarks):
            raise ValueError(f"names must name each of the {len(landmarks)} landmarks, got {len(names)}")
        if variety_s > 0 and names is None:
            raise ValueError("variety_s needs the landmarks' names")
        if not (glance_s > 0 and interval_s >= glance_s):
            raise ValueError(f"need 0 < glance_s <= interval_s, got {glance_s!r}, {interval_s!r}")
        if not (scan_s > 0 and scan_interval_s >= scan_s):
            raise ValueError(f"need 0 < scan_s <= scan_interval_s, got {scan_s!r}, {scan_interval_s!r}")
        if not (scan_range > 0):
            raise ValueError(f"scan_range must be positive, got {scan_range!r}")
        self.scan_std_xy, self.scan_std_theta, self.scan_evidence = scan_std_xy, scan_std_theta, scan_evidence
        self.scan_s, self.scan_interval_s, self.scan_range, self.scan_z = scan_s, scan_interval_s, scan_range, scan_z
        self.scan = bool(scan)
        self._scan_dir = 1.0  # The next scan's direction (+1: right to left); alternates.
        self._scanning = False
        self.scans = 0  # Glances that were scans, in all.
        self.landmarks = [tuple(float(v) for v in p) for p in landmarks]
        self.std_xy, self.std_theta, self.lost_evidence = std_xy, std_theta, lost_evidence
        self.glance_s, self.interval_s, self.max_pan, self.sweep = glance_s, interval_s, max_pan, sweep
        self._start = -math.inf
        self._until = -math.inf
        self._next = -math.inf
        self._target: tuple[float, float, float] | None = None
        self.glances = 0  # Glances started, in all (the benchmark counts them).
        self.variety_s, self.variety_angle = float(variety_s), float(variety_angle)
        self.names = list(names) if names is not None else None
        self._seen: dict[str, float] = {}  # Landmark name -> the last capture time a frame showed it.
        self.variety_glances = 0  # Glances started because the frames lacked variety (the robot was sure).

    def reset(self) -> None:
        self._until, self._next, self._target, self._scanning = -math.inf, -math.inf, None, False

    def saw(self, t: float, names) -> None:
        """A frame captured at game time `t` showed these landmarks (their names)."""
        for name in names:
            self._seen[name] = t

    def _recent(self, t: float, pose) -> list[float]:
        """Directions (team frame, radians) from `pose` to the landmarks seen in the last `variety_s`."""
        out = []
        for k, name in enumerate(self.names):
            if self._seen.get(name, -math.inf) >= t - self.variety_s:
                x, y, _ = self.landmarks[k]
                out.append(math.atan2(y - pose[1], x - pose[0]))
        return out

    def target(self, t: float, pose, std_xy: float, std_theta: float,
               evidence: float = 1.0) -> tuple[float, float, float] | None:
        """The landmark to look at now, or None (look at the ball)."""
        if t < self._until:
            return self._swept(t, pose)
        sure = std_xy <= self.std_xy and std_theta <= self.std_theta and evidence >= self.lost_evidence
        if t < self._next:
            return None
        recent = self._recent(t, pose) if self.variety_s > 0 else None
        narrow = recent is not None and _spread(recent) < self.variety_angle
        if sure and not narrow:
            return None
        if self.scan and (std_xy > self.scan_std_xy or std_theta > self.scan_std_theta
                          or evidence < self.scan_evidence):
            self._scanning, self._target = True, None
            self._start, self._until, self._next = t, t + self.scan_s, t + self.scan_interval_s
            self._scan_dir = -self._scan_dir
            self.glances += 1
            self.scans += 1
            return self._swept(t, pose)
        best = self._nearest(pose, recent if narrow else None)
        if best is None:
            return None
        if sure:
            self.variety_glances += 1
        self._target, self._until, self._next, self._scanning = best, t + self.glance_s, t + self.interval_s, False
        self._start = t
        self.glances += 1
        return self._swept(t, pose)

    def _nearest(self, pose, recent) -> tuple[float, float, float] | None:
        """The landmark nearest the heading within the pan's reach; with `recent` (directions of the
        landmarks seen lately), only one that widens their spread to `variety_angle`, or failing that
        the one that widens it most (None if none widens it)."""
        best, best_key = None, (math.inf, math.inf)
        for point in self.landmarks:
            direction = math.atan2(point[1] - pose[1], point[0] - pose[0])
            turn = abs(wrap_angle(direction - pose[2]))
            if turn > self.max_pan:
                continue
            key = (0.0, turn)
            if recent:  # (None: any landmark; none seen lately: any, nearest the heading.)
                spread = _spread(recent + [direction])
                if spread <= _spread(recent) + 1e-9:
                    continue  # Nothing new: in the arc already seen.
                key = (0.0, turn) if spread >= self.variety_angle else (1.0, -spread)
            if key < best_key:
                best, best_key = point, key
        return best

    def _swept(self, t: float, pose) -> tuple[float, float, float]:
        """The target turned about the robot by the sweep's angle now (a scan's: the pan's whole reach)."""
        if self._scanning:
            # Robot-relative: the pan this gives is the angle itself, whatever the estimate's error.
            share = min(max((t - self._start) / self.scan_s, 0.0), 1.0)
            angle = pose[2] + self._scan_dir * self.max_pan * (2.0 * share - 1.0)
            return (pose[0] + self.scan_range * math.cos(angle), pose[1] + self.scan_range * math.sin(angle),
                    self.scan_z)
        x, y, z = self._target
        angle = self.sweep * math.sin(2 * math.pi * (t - self._start) / self.glance_s)
        dx, dy = x - pose[0], y - pose[1]
        c, s = math.cos(angle), math.sin(angle)
        return pose[0] + c * dx - s * dy, pose[1] + s * dx + c * dy, z


def _spread(directions: list[float]) -> float:
    """The width (radians) of the narrowest arc holding all `directions`; 0 for one or none."""
    if len(directions) < 2:
        return 0.0
    a = sorted(d % (2 * math.pi) for d in directions)
    gaps = [b - c for b, c in zip(a[1:], a[:-1])] + [a[0] + 2 * math.pi - a[-1]]
    return 2 * math.pi - max(gaps)
