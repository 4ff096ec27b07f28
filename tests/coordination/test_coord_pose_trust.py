"""The shared ball weighs each teammate's sighting by the self-localisation uncertainty it sent."""

from __future__ import annotations

import math

from arena.dimensions import DEFAULT_FIELD
from coordination.config import CoordinationConfig
from coordination.messages import CoordinationMessage
from coordination.shared_ball import pose_trust
from coordination.world_model import WorldModel


def _heard(sender, ball, pose_std=0.0, heading_std=0.0, dist=1.0):
    return CoordinationMessage(team="blue", sender=sender, seq=1, send_time=1.0, pose=(0.0, 0.0, 0.0), ball=ball,
                               ball_age=0.0, ball_confidence=1.0, ball_distance=dist, role=None,
                               pose_std=pose_std, heading_std=heading_std)


def test_pose_trust_falls_with_the_sent_uncertainty():
    assert pose_trust(_heard(2, (1.0, 0.0))) == 1.0  # 0: not given (noisy, truth levels).
    assert pose_trust(_heard(2, (1.0, 0.0), pose_std=0.3)) == 0.5
    assert pose_trust(_heard(2, (1.0, 0.0), pose_std=0.6, heading_std=0.3)) < 0.25
    assert pose_trust(_heard(2, (1.0, 0.0), heading_std=0.3, dist=math.inf)) == 1.0  # Distance unknown.


def test_a_teammate_unsure_of_its_pose_pulls_the_shared_ball_less():
    """Two sightings 0.4 m apart (within the fusion gate): the sure one's wins, not the midpoint."""
    wm = WorldModel("blue", 1, CoordinationConfig(), DEFAULT_FIELD)
    wm.ingest(_heard(2, (1.0, 0.0)), 1.0)
    wm.ingest(_heard(3, (1.4, 0.0), pose_std=0.6, heading_std=0.3), 1.0)
    shared = wm.shared_ball(1.0)
    assert shared is not None and shared.sources == 2
    assert 1.0 < shared.position[0] < 1.1, shared.position
    even = WorldModel("blue", 1, CoordinationConfig(), DEFAULT_FIELD)
    even.ingest(_heard(2, (1.0, 0.0)), 1.0)
    even.ingest(_heard(3, (1.4, 0.0)), 1.0)
    assert abs(even.shared_ball(1.0).position[0] - 1.2) < 1e-9  # Both sure: the midpoint.
