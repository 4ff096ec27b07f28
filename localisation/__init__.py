"""Self-localisation: where a robot is on the field from its odometry and the landmarks it sees.

Pure numpy: no MuJoCo, no OpenCV. A sibling of `perception/` (which turns
pixels into landmark percepts, `perception.landmarks`); it imports only
`arena.dimensions` numbers. `mcl.MonteCarloLocaliser` is a particle filter
(Monte-Carlo localisation) with sensor resetting (Lenser & Veloso, ICRA 2000);
`odometry` turns the walk's command into the motion the filter predicts.
docs/localisation.md describes both and the figures `switchsim bench
localisation` measures.
"""

from localisation.mcl import MonteCarloLocaliser, PoseEstimate
from localisation.mcl_config import MCLConfig
from localisation.odometry import Odometry, OdometryConfig

__all__ = ["MCLConfig", "MonteCarloLocaliser", "Odometry", "OdometryConfig", "PoseEstimate"]
