"""Monte-Carlo localisation with sensor resetting, vectorised over the particles.

Pure numpy. A particle is a pose (x, y, heading) in the robot's team frame.

    mcl = MonteCarloLocaliser(landmarks, MCLConfig(), rng)   # landmarks: {name: (x, y)}, team frame
    mcl.reset((x, y, heading))            # a known placement (kick-off, penalty, return)
    mcl.predict((dx, dy, dtheta))         # odometry of one brain period, robot frame
    mcl.update(percepts, since)           # landmark percepts of one frame (perception.landmarks)
    est = mcl.estimate()                  # weighted mean, covariance, std

Motion update: each particle moves by the odometry plus Gaussian noise whose
standard deviation grows with the motion (`trans_noise`, `rot_noise`, per
unit moved) plus a floor per period (slip, pushes).

Sensor update: each percept's likelihood, for each particle, is a Gaussian in
the bearing error (and in the distance error when the percept has a distance),
mixed with a floor (`outlier`) so one false or misidentified percept cannot
wipe the cloud out. The percept belongs to the frame's capture time; the
particles are taken back by the odometry `since` then before comparing.

Sensor resetting (Lenser & Veloso, "Sensor resetting localization for poorly
modelled mobile robots", ICRA 2000): the mean likelihood of the frame's
percepts over the cloud (per percept, a geometric mean) says how well the
cloud explains what the robot sees. Its running average `evidence` below
`reset_threshold` replaces a share 1 − evidence / threshold of the particles
with poses drawn from the percepts themselves: around a landmark at the seen
distance, facing so that it lies at the seen bearing (for a percept with no
distance, anywhere on the carpet facing it). A robot carried somewhere else (a
kidnap) therefore recovers within a few frames of seeing a landmark, not
after its cloud has diffused there.

Augmented MCL (Thrun, Burgard & Fox, *Probabilistic Robotics*, 2005, table 8.3
and ch. 8.3.5): the absolute threshold misses a kidnap whose wrong cloud still
half-explains the percepts (a spread cloud, a landmark seen at about the
remembered bearing). So a second test compares the frame evidence's short-term
average `w_fast` (rate `alpha_fast`) with its long-term average `w_slow`
(rate `alpha_slow`): a share max(0, 1 − w_fast / (`reset_ratio` × w_slow)) of
the particles is reset, the larger of the two shares wins. (`reset_ratio` 1 is
the book's rule; a match's frame evidence is so noisy, one landmark at a time,
that the book's rule resets all the time: resetting starts only when the
short-term average falls below that share of the long-term one.) Off by
default (`MCLConfig.augmented`): in the bench's matches it found kidnapped
robots again in 3-6 s instead of 16-26 s, but open play was 1.5 points less
often within 0.3 m and 15 degrees. A robot that always sees poorly
(far landmarks, a bad camera) has a low `w_slow` as well and does not reset;
one whose evidence falls from its usual level does (docs/localisation.md,
"Kidnap recovery (session 11)").

Resampling: systematic (low variance), when the effective sample size drops
below `resample_below` × N.
"""

from __future__ import annotations

import math
from typing import Iterable, Mapping, NamedTuple

import numpy as np

from localisation.mcl_config import MCLConfig

TWO_PI = 2.0 * math.pi


class PoseEstimate(NamedTuple):
    """The filter's belief: the weighted mean pose and its spread.

    Attributes:
      pose: (x, y, heading), team frame; heading the circular mean.
      covariance: (3, 3) of (x, y, heading), heading deviations wrapped about the mean.
      std_xy: sqrt of the larger eigenvalue of the position covariance, metres.
      std_theta: heading standard deviation, radians.
    """

    pose: tuple[float, float, float]
    covariance: np.ndarray
    std_xy: float
    std_theta: float


class MonteCarloLocaliser:
    """A particle filter over (x, y, heading) in one frame (see the module docstring).

    Args:
      landmarks: {name: (x, y)} of every landmark a percept may name, in the filter's frame.
      config: its parameters.
      rng: its own random generator (a child of the match's: it shifts no other part's draws).
      start: the initial pose, or None for a cloud spread over the whole carpet.
    """

    def __init__(self, landmarks: Mapping[str, tuple[float, float]], config: MCLConfig | None = None,
                 rng: np.random.Generator | None = None, start: tuple[float, float, float] | None = None):
        self.config = config or MCLConfig()
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.landmarks = {name: (float(x), float(y)) for name, (x, y) in landmarks.items()}
        n = self.config.particles
        self.particles = np.zeros((n, 3))
        self.weights = np.full(n, 1.0 / n)
        self._scale, self._shift = np.zeros(3), np.zeros(3)  # `predict`'s scratch (the shift's heading stays 0).
        self._mean = np.zeros(3)  # `estimate`'s scratch.
        self._steps: dict[int, np.ndarray] = {}  # `_resample`'s 0, 1, ..., keep - 1, by keep.
        self._bounds = np.array(self.config.bounds, dtype=float)
        self.evidence = 1.0
        self.w_slow = self.w_fast = None  # Augmented MCL's averages; the first frame's evidence starts both.
        self.resets = 0  # Particles replaced by sensor resetting, in all.
        self.dropped = 0  # Percepts naming no known landmark (counted, not used).
        if start is None:
            self.reset_uniform()
        else:
            self.reset(start)

    # --- resets ---------------------------------------------------------------------------------

    def reset(self, pose: tuple[float, float, float], sigma_xy: float | None = None,
              sigma_theta: float | None = None) -> None:
        """The robot was put at `pose` (a known placement): a tight cloud around it."""
        c = self.config
        sxy = c.place_xy if sigma_xy is None else sigma_xy
        sth = c.place_theta if sigma_theta is None else sigma_theta
        n = c.particles
        self.particles[:, 0] = pose[0] + self.rng.normal(0.0, sxy, n)
        self.particles[:, 1] = pose[1] + self.rng.normal(0.0, sxy, n)
        self.particles[:, 2] = _wrap(pose[2] + self.rng.normal(0.0, sth, n))
        self.weights.fill(1.0 / n)
        self.evidence = 1.0

    def reset_uniform(self) -> None:
        """Nothing known: particles anywhere on the carpet, facing anywhere."""
        n, (hx, hy) = self.config.particles, self.config.bounds
        self.particles[:, 0] = self.rng.uniform(-hx, hx, n)
        self.particles[:, 1] = self.rng.uniform(-hy, hy, n)
        self.particles[:, 2] = self.rng.uniform(-math.pi, math.pi, n)
        self.weights.fill(1.0 / n)
        self.evidence = 0.0

    def spread(self, sigma_xy: float | None = None, sigma_theta: float | None = None) -> None:
        """Less sure than before (a fall): every particle jittered."""
        c = self.config
        sxy = c.fall_xy if sigma_xy is None else sigma_xy
        sth = c.fall_theta if sigma_theta is None else sigma_theta
        n = c.particles
        self.particles[:, :2] += self.rng.normal(0.0, sxy, (n, 2))
        self.particles[:, 2] = _wrap(self.particles[:, 2] + self.rng.normal(0.0, sth, n))

    # --- motion ---------------------------------------------------------------------------------

    def predict(self, delta: tuple[float, float, float]) -> None:
        """Move every particle by the odometry `delta` (dx, dy, dtheta; robot frame) with noise."""
        c = self.config
        n = c.particles
        dx, dy, dth = delta
        dist = math.hypot(dx, dy)
        sxy = c.trans_noise * dist + c.drift_xy
        moving = dist > 0.0 or dth != 0.0
        sth = c.rot_noise * abs(dth) + c.drift_theta + (c.walk_theta if moving else 0.0)
        # Each particle's own motion (dx, dy plus noise; the heading's noise), in as few numpy calls
        # as the arithmetic allows: with 150 particles the calls, not the numbers, are the cost.
        # `standard_normal` draws the same z, in the same order, as `normal(0, 1)` (which returns
        # 0 + 1 * z) at a third of its cost; adding 0 to the heading's noise changes no number.
        m = self.rng.standard_normal((n, 3))
        scale, shift = self._scale, self._shift
        scale[0] = scale[1] = sxy
        scale[2] = sth
        shift[0], shift[1] = dx, dy
        m *= scale
        m += shift
        p = self.particles
        th = p[:, 2]
        cos, sin = np.cos(th), np.sin(th)
        heading = th + dth  # A new array: the old headings are read above, then overwritten below.
        heading += m[:, 2]
        p[:, 0] += cos * m[:, 0] - sin * m[:, 1]
        p[:, 1] += sin * m[:, 0] + cos * m[:, 1]
        _wrap_into(heading, p[:, 2])

    # --- sensing --------------------------------------------------------------------------------

    def likelihood(self, percepts, particles: np.ndarray | None = None) -> tuple[np.ndarray, int]:
        """(per-particle likelihood of all usable percepts, their count) at `particles` (default the cloud)."""
        p = self.particles if particles is None else particles
        floor = self.config.outlier
        known = []
        for percept in percepts:
            lm = self.landmarks.get(percept.name)
            if lm is None:
                self.dropped += 1
            else:
                known.append((lm, percept))
        if not known:
            return np.ones(len(p)), 0
        # All percepts at once: (particles, percepts) arrays, one numpy call per step (numpy's per-call
        # overhead, not the arithmetic, is most of the cost: one array of the percepts' numbers).
        lx, ly, bearing, bearing_sigma = np.array([(lm[0], lm[1], q.bearing, q.bearing_sigma) for lm, q in known]).T
        dx, dy = lx - p[:, 0:1], ly - p[:, 1:2]
        err = _wrap(np.arctan2(dy, dx) - p[:, 2:3] - bearing) / bearing_sigma
        q = err * err
        ranged = [j for j, (_, percept) in enumerate(known) if percept.distance is not None]
        if ranged:
            distance, distance_sigma = np.array([(known[j][1].distance, known[j][1].distance_sigma)
                                                 for j in ranged]).T
            if len(ranged) == len(known):  # All ranged: no gather, no scatter.
                e = (np.hypot(dx, dy) - distance) / distance_sigma
                q += e * e
            else:
                e = (np.hypot(dx[:, ranged], dy[:, ranged]) - distance) / distance_sigma
                q[:, ranged] += e * e
        like = floor + (1.0 - floor) * np.exp(-0.5 * q)
        if len(known) == 1:
            return like[:, 0].copy(), 1  # 1 × like, exactly.
        # The product along each row runs in percept order, as one percept at a time would
        # (numpy multiplies a reduction sequentially; only sums are pairwise).
        return like.prod(axis=1), len(known)

    def update(self, percepts: Iterable, since: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> float:
        """Weigh the cloud by one frame's percepts; reset from them when the evidence is low.

        `since`: the odometry from the frame's capture until now (robot frame at capture). Returns
        this frame's evidence (per-percept geometric mean of the cloud's mean likelihood), or NaN
        when no percept named a known landmark."""
        percepts = list(percepts)
        then = _move_back(self.particles, since)
        like, used = self.likelihood(percepts, then)
        if used == 0:
            return math.nan
        like = self._weigh_carpet(like, self.particles)
        c = self.config
        frame_evidence = float(np.dot(self.weights, like)) ** (1.0 / used)
        self.evidence += c.evidence_rate * (frame_evidence - self.evidence)
        w = self.weights * like
        total = w.sum()
        if not (total > 0 and math.isfinite(total)):
            w = np.full(len(w), 1.0 / len(w))
        else:
            w /= total
        self.weights = w
        share = max(0.0, 1.0 - self.evidence / c.reset_threshold)
        if c.augmented:
            if self.w_slow is None:
                self.w_slow = self.w_fast = frame_evidence
            else:
                self.w_slow += c.alpha_slow * (frame_evidence - self.w_slow)
                self.w_fast += c.alpha_fast * (frame_evidence - self.w_fast)
            if self.w_slow > 0:
                share = max(share, 1.0 - self.w_fast / (c.reset_ratio * self.w_slow))
        # One landmark alone only says "somewhere on a ring": reset from two or more, which the
        # new poses must all agree with (they are weighed by every percept of the frame), or from
        # one with a distance (`reset_from_ranged`): the ring, narrowed by the next landmark seen.
        enough = used >= c.reset_min_percepts or (
            c.reset_from_ranged and any(q.distance is not None and q.name in self.landmarks for q in percepts))
        k = int(round(share * c.particles)) if enough else 0
        if k > 0:
            self._sensor_reset(k, percepts, since)
        elif 1.0 / float(np.dot(w, w)) < c.resample_below * c.particles:
            self.particles = self._resample()
            self.weights = np.full(c.particles, 1.0 / c.particles)
        return frame_evidence

    def _weigh_carpet(self, like: np.ndarray, p: np.ndarray) -> np.ndarray:
        """`like` × 1 for poses on the carpet, × `outlier` off it (where only a penalised robot
        waits); `like` itself when every particle is on the carpet (× 1, exactly)."""
        within = np.abs(p[:, :2]) <= self._bounds  # (x, y) of each particle against the half sizes.
        if within.all():
            return like
        return like * np.where(within.all(axis=1), 1.0, self.config.outlier)

    def _resample(self, keep: int | None = None) -> np.ndarray:
        """Systematic resampling into `keep` particles (default all); weights become uniform."""
        n = self.config.particles
        keep = n if keep is None else keep
        steps = self._steps.get(keep)
        if steps is None:
            steps = self._steps[keep] = np.arange(keep)
        positions = (self.rng.random() + steps) / keep
        index = np.searchsorted(np.cumsum(self.weights), positions)
        np.minimum(index, n - 1, out=index)
        return self.particles[index]  # Fancy indexing copies.

    def _sensor_reset(self, k: int, percepts: list, since) -> None:
        """Replace k particles with poses drawn from the percepts (Lenser & Veloso), then weigh all."""
        n = self.config.particles
        kept = self._resample(n - k)
        fresh = self._from_percepts(k, percepts)
        if fresh is None:
            return
        # Poses at capture time, brought forward to now by the odometry since.
        fresh = _move_forward(fresh, since)
        self.particles = np.concatenate([kept, fresh])
        like, _ = self.likelihood(percepts, _move_back(self.particles, since))
        like = self._weigh_carpet(like, self.particles)
        total = like.sum()
        self.weights = like / total if total > 0 else np.full(n, 1.0 / n)
        self.resets += k

    def _from_percepts(self, k: int, percepts: list) -> np.ndarray | None:
        known = [p for p in percepts if p.name in self.landmarks]
        if not known:
            return None
        ranged = [p for p in known if p.distance is not None]
        pool = ranged or known
        hx, hy = self.config.bounds
        out = np.empty((k, 3))
        choice = self.rng.integers(len(pool), size=k)
        for j, percept in enumerate(pool):
            rows = np.flatnonzero(choice == j)
            if not len(rows):
                continue
            m = len(rows)
            lx, ly = self.landmarks[percept.name]
            if percept.distance is not None:
                d = np.maximum(percept.distance + self.rng.normal(0.0, percept.distance_sigma, m), 0.05)
                phi = self.rng.uniform(-math.pi, math.pi, m)
                x, y = lx + d * np.cos(phi), ly + d * np.sin(phi)
                # Poses off the carpet are impossible: mirror them back through the landmark, and
                # clamp what is still off.
                off = (np.abs(x) > hx) | (np.abs(y) > hy)
                x[off], y[off] = lx - d[off] * np.cos(phi[off]), ly - d[off] * np.sin(phi[off])
                x, y = np.clip(x, -hx, hx), np.clip(y, -hy, hy)
            else:
                x, y = self.rng.uniform(-hx, hx, m), self.rng.uniform(-hy, hy, m)
            bearing = percept.bearing + self.rng.normal(0.0, percept.bearing_sigma, m)
            out[rows, 0], out[rows, 1] = x, y
            out[rows, 2] = _wrap(np.arctan2(ly - y, lx - x) - bearing)
        return out

    # --- the belief -----------------------------------------------------------------------------

    def estimate(self) -> PoseEstimate:
        """The weighted mean pose of the cloud's heaviest mode (circular mean heading), and the
        weighted covariance of the whole cloud about it (so a split cloud reports its spread)."""
        w, p = self.weights, self.particles
        c = self.config
        x, y = float(np.dot(w, p[:, 0])), float(np.dot(w, p[:, 1]))
        sin, cos = np.sin(p[:, 2]), np.cos(p[:, 2])
        theta = math.atan2(float(np.dot(w, sin)), float(np.dot(w, cos)))
        mean = self._mean
        mean[0], mean[1], mean[2] = x, y, theta
        d = np.subtract(p, mean)  # Each column less its mean, in one call; the heading's then wrapped.
        _wrap_into(d[:, 2], d[:, 2])
        cov = (d * w[:, None]).T @ d
        (sxx, _, _), (_, syy, _), (_, _, stt) = rows = cov.tolist()  # Python floats: the same numbers.
        if sxx + syy <= (c.cluster_xy / 2) ** 2 and stt <= (c.cluster_theta / 2) ** 2:
            return _estimate(x, y, theta, cov, rows)  # One compact mode: its mean is the cloud's.
        # The heaviest cell of a coarse grid (cluster_xy squares, 8 heading sectors) picks the mode.
        # Cells numbered densely in (x, y, sector) order: the first heaviest is the same cell as a sort's.
        ix = np.floor(p[:, 0] / c.cluster_xy).astype(np.int64)
        iy = np.floor(p[:, 1] / c.cluster_xy).astype(np.int64)
        ix -= ix.min()
        iy -= iy.min()
        cells = (ix * (int(iy.max()) + 1) + iy) * 8 + np.floor((p[:, 2] + math.pi) / (TWO_PI / 8)).astype(np.int64) % 8
        seed = int(np.argmax(np.bincount(cells, weights=w)))
        members = cells == seed
        wm = w[members]
        sm = wm.sum()
        cx, cy = float(np.dot(wm, p[members, 0]) / sm), float(np.dot(wm, p[members, 1]) / sm)
        ct = math.atan2(float(np.dot(wm, np.sin(p[members, 2]))), float(np.dot(wm, np.cos(p[members, 2]))))
        near = ((np.abs(p[:, 0] - cx) <= c.cluster_xy) & (np.abs(p[:, 1] - cy) <= c.cluster_xy)
                & (np.abs(_wrap(p[:, 2] - ct)) <= c.cluster_theta))
        wn = w[near]
        sn = wn.sum()
        x, y = float(np.dot(wn, p[near, 0]) / sn), float(np.dot(wn, p[near, 1]) / sn)
        theta = math.atan2(float(np.dot(wn, sin[near])), float(np.dot(wn, cos[near])))
        d = np.column_stack([p[:, 0] - x, p[:, 1] - y, _wrap(p[:, 2] - theta)])
        return _estimate(x, y, theta, (d * w[:, None]).T @ d)


def _estimate(x: float, y: float, theta: float, cov: np.ndarray, rows: list | None = None) -> PoseEstimate:
    # The larger eigenvalue of the 2x2 position block, in closed form. `rows`: `cov.tolist()` if
    # already made (Python floats: the same IEEE arithmetic as numpy's scalars, cheaper).
    (a, b, _), (_, d, _), (_, _, tt) = cov.tolist() if rows is None else rows
    big = (a + d) / 2 + math.sqrt(max(((a - d) / 2) ** 2 + b * b, 0.0))
    return PoseEstimate((x, y, theta), cov, math.sqrt(max(big, 0.0)), math.sqrt(max(tt, 0.0)))


def _wrap(angle):
    return (angle + math.pi) % TWO_PI - math.pi


def _wrap_into(angle: np.ndarray, out: np.ndarray) -> np.ndarray:
    """`_wrap(angle)` written into `out`: the same operations, with `angle` as the scratch."""
    angle += math.pi
    np.remainder(angle, TWO_PI, out=angle)
    return np.subtract(angle, math.pi, out=out)


def _move_back(particles: np.ndarray, delta) -> np.ndarray:
    """Each particle's pose before it moved by `delta` (robot frame at the earlier pose)."""
    dx, dy, dth = delta
    if dx == 0.0 and dy == 0.0 and dth == 0.0:
        return particles
    th = particles[:, 2] - dth
    cos, sin = np.cos(th), np.sin(th)
    out = np.empty_like(particles)
    np.subtract(particles[:, 0], cos * dx - sin * dy, out=out[:, 0])
    np.subtract(particles[:, 1], sin * dx + cos * dy, out=out[:, 1])
    _wrap_into(th, out[:, 2])
    return out


def _move_forward(particles: np.ndarray, delta) -> np.ndarray:
    dx, dy, dth = delta
    th = particles[:, 2]
    cos, sin = np.cos(th), np.sin(th)
    out = np.empty_like(particles)
    np.subtract(particles[:, 0] + cos * dx, sin * dy, out=out[:, 0])
    np.add(particles[:, 1] + sin * dx, cos * dy, out=out[:, 1])
    _wrap_into(th + dth, out[:, 2])
    return out
