"""The team's ball: sightings fused into one estimate, and how much a teammate's sighting counts.

`fuse_ball` is the shared-ball fusion a `WorldModel` runs over its own and its
teammates' estimates (docs/coordination.md); `pose_trust` weighs a teammate's
sighting down by the self-localisation uncertainty it sent (docs/localisation.md).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Iterable

from coordination.messages import CoordinationMessage
from coordination.utilities import Point


@dataclasses.dataclass(frozen=True, slots=True)
class SharedBall:
    """The team's fused ball estimate, as one robot's model holds it.

    Attributes:
        position: (x, y) in the team frame.
        age: age (s) of the youngest estimate that went into it.
        confidence: 1 − Π(1 − w_i) over the fused estimates' weights, in [0, 1].
        sources: how many estimates were fused.
    """

    position: Point
    age: float
    confidence: float
    sources: int


def fuse_ball(estimates: Iterable[tuple[Point, float, float]], timeout: float, tau: float,
              gate: float = math.inf) -> SharedBall | None:
    """Fuse (position, age, confidence) estimates into one; None when none is usable.

    Weight of an estimate: confidence · exp(−age / tau); estimates older than
    `timeout` or with no confidence are left out, and so are those farther than
    `gate` metres from the youngest one: after the ball was moved (kicked, put
    back by the referee) the older sightings are of where it was, and averaging
    them in would put the team's ball where it never was.
    """
    usable = [(xy, age, conf) for xy, age, conf in estimates if 0.0 <= age <= timeout and conf > 0.0]
    if not usable:
        return None
    anchor = min(usable, key=lambda e: e[1])[0]
    sw = swx = swy = 0.0
    miss = 1.0
    youngest = math.inf
    n = 0
    for (x, y), age, conf in usable:
        if math.hypot(x - anchor[0], y - anchor[1]) > gate:
            continue
        w = conf * math.exp(-age / tau)
        sw += w
        swx += w * x
        swy += w * y
        miss *= 1.0 - min(w, 1.0)
        youngest = min(youngest, age)
        n += 1
    if n == 0 or sw <= 0.0:
        return None
    return SharedBall((swx / sw, swy / sw), youngest, 1.0 - miss, n)


# Metres: a teammate's ball whose field position is this unsure from the sender's own pose error
# counts half (issue 14's "within 0.3 m" of a localised robot).
POSE_TRUST_M = 0.3


def pose_trust(message: CoordinationMessage) -> float:
    """How much a teammate's ball counts, in (0, 1], from the self-localisation uncertainty it sent
    (message v3 `pose_std`, `heading_std`; 0 when not given): its position std and its heading std
    times its distance to the ball put the ball's field position off by about that much."""
    distance = message.ball_distance if math.isfinite(message.ball_distance) else 0.0  # inf: unknown.
    spread = math.hypot(message.pose_std, message.heading_std * distance)
    return 1.0 / (1.0 + (spread / POSE_TRUST_M) ** 2)
