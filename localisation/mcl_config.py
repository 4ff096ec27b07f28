"""The Monte-Carlo localiser's settings (`localisation.mcl.MonteCarloLocaliser`): particles, motion
noise, sensor model, resetting and resampling, each with its unit and why it has its value
(docs/localisation.md)."""

from __future__ import annotations

import dataclasses
import math


@dataclasses.dataclass(frozen=True)
class MCLConfig:
    """Parameters of the particle filter. Metres, radians; per brain period where it says so.

    Attributes:
      particles: the cloud's size.
      trans_noise: translation noise per metre moved (standard deviation).
      rot_noise: heading noise per radian turned.
      drift_xy: translation noise per brain period even standing (slip, pushes), metres.
      drift_theta: heading noise per brain period, radians.
      walk_theta: further heading noise per brain period while the robot moves, radians: the trot
        turns the trunk in ways the command does not say (measured in a match, seed 1: the
        heading's odometry error grows by 0.2-0.4 rad a second of walking, ~0.04 a period; 0.06 here,
        as pushes and collisions come on top).
      outlier: the likelihood floor of one percept (a false or misread landmark).
      reset_threshold: sensor resetting starts when the running evidence falls below this.
      evidence_rate: weight of a new frame in the running evidence.
      reset_min_percepts: least landmarks in one frame to reset from...
      reset_from_ranged: ...or one landmark with a distance (a ring of poses, each facing it at the
        seen bearing; the next landmark seen picks the right part). A kidnapped robot that watches
        the ball or scans seldom has two landmarks in one frame: in a match (seed 0) the two-landmark
        rule took 4-6 s to recover from a kidnap.
      augmented: also reset by Augmented MCL (Thrun, Burgard & Fox, Probabilistic Robotics ch. 8.3.5):
        a share max(0, 1 - w_fast / (reset_ratio * w_slow)) of the particles, the short-term average of the frame
        evidence against its long-term one. After the landmark misreads were mended (session 11)
        the absolute threshold alone left kidnapped robots lost for 16-26 s: their wrong cloud
        still half-explained the percepts (docs/localisation.md, "Kidnap recovery (session 11)").
        Off by default: on (reset_ratio 0.7), the bench's default run (seeds 0-1) found its 2 kidnaps
        in 3.2 / 6.2 s instead of 16.3 / 25.8 s and was within 0.3 m / 15 deg 83.4 % instead of 78.1 %,
        but open play fell from 83.7 to 82.2 % (N = 2 matches each), and open play is what counts.
      alpha_slow, alpha_fast: the two averages' weights of a new frame (0 < alpha_slow < alpha_fast
        <= 1); chosen by the sweep in that section.
      reset_ratio: resetting starts when w_fast falls below this share of w_slow (the book: 1). In a
        match the frame evidence of one landmark at a time swings 0.05-0.7 and the book's rule reset
        ~16000 particles a minute in seed 0, within 0.3 m / 15 deg fell 71.6 -> 55.9 %; 0.5 never
        reset, 0.8 helped seed 0 and broke seed 1, 0.7 helped both (the match sweep in that section).
      cluster_xy, cluster_theta: the estimate is the weighted mean of the particles within these
        of the heaviest cell of a coarse grid (one mode of a cloud that may have several), m and rad.
      resample_below: resample when the effective sample size is below this share of the particles.
      place_xy, place_theta: standard deviation of a known placement (the referee's hand), m and rad.
      fall_xy, fall_theta: spread added after the robot fell and got up, m and rad.
      bounds: (half length, half width) of the carpet: where reset poses may be drawn.
    """

    particles: int = 150
    trans_noise: float = 0.15
    rot_noise: float = 0.15
    drift_xy: float = 0.004
    drift_theta: float = 0.006
    walk_theta: float = 0.06
    outlier: float = 0.05
    reset_threshold: float = 0.15
    evidence_rate: float = 0.15
    reset_min_percepts: int = 2
    reset_from_ranged: bool = True
    augmented: bool = False  # Off: not better in open play (see the doc); 0.7 below if turned on.
    alpha_slow: float = 0.03
    alpha_fast: float = 0.1
    reset_ratio: float = 0.7
    cluster_xy: float = 0.5
    cluster_theta: float = 0.6
    resample_below: float = 0.5
    place_xy: float = 0.05
    place_theta: float = 0.05
    fall_xy: float = 0.1
    fall_theta: float = 0.6
    bounds: tuple[float, float] = (3.0, 2.0)

    def __post_init__(self):
        if not (isinstance(self.particles, int) and 10 <= self.particles <= 100_000):
            raise ValueError(f"MCLConfig.particles must be an int from 10 to 100000, got {self.particles!r}")
        for name in ("trans_noise", "rot_noise", "drift_xy", "drift_theta", "walk_theta", "place_xy", "place_theta",
                     "fall_xy", "fall_theta"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"MCLConfig.{name} must be zero or positive, got {value!r}")
        if not (isinstance(self.reset_min_percepts, int) and self.reset_min_percepts >= 1):
            raise ValueError(f"MCLConfig.reset_min_percepts must be an int >= 1, got {self.reset_min_percepts!r}")
        for name in ("cluster_xy", "cluster_theta"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise ValueError(f"MCLConfig.{name} must be positive, got {getattr(self, name)!r}")
        for name in ("outlier", "reset_threshold", "evidence_rate", "resample_below", "reset_ratio"):
            value = getattr(self, name)
            if not (0.0 < value <= 1.0):
                raise ValueError(f"MCLConfig.{name} must be in (0, 1], got {value!r}")
        if not isinstance(self.augmented, bool):
            raise ValueError(f"MCLConfig.augmented must be true or false, got {self.augmented!r}")
        for name in ("alpha_slow", "alpha_fast"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and 0.0 < value <= 1.0):
                raise ValueError(f"MCLConfig.{name} must be in (0, 1], got {value!r}")
        if not self.alpha_slow < self.alpha_fast:
            raise ValueError(f"MCLConfig.alpha_slow ({self.alpha_slow!r}) must be less than "
                             f"alpha_fast ({self.alpha_fast!r}): the long-term average is the slower")
        if not (len(self.bounds) == 2 and all(math.isfinite(b) and b > 0 for b in self.bounds)):
            raise ValueError(f"MCLConfig.bounds must be two positive numbers, got {self.bounds!r}")
