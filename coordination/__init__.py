"""Team-level decisions: utilities, role allocation, ideal positions, radio, global model. Imports no MuJoCo.

Modules, one concept each:
- `roles`: the Role enum and player-number conventions (player 1 is the goalkeeper).
- `config`: CoordinationConfig and RadioConfig (frozen, validated, `from_dict`).
- `utilities`: the paper's striker / defender / supporter utilities (lower is better).
- `allocation`: the strategies "switch", "noswitch", "static", "optimal", by name.
- `positions`: each role's ideal pose.
- `messages`: CoordinationMessage and its versioned binary wire format.
- `radio`: the lossy, delayed team broadcast channel.
- `world_model`: each robot's model of its team and its own role decision.

Everything is in the team frame (own goal at x = −L/2, attacking +x), SI units,
poses (x, y, heading).
"""

from coordination.allocation import STRATEGIES, allocate, get_strategy, total_utility
from coordination.config import ANGLE_FACING, ANGLE_GOAL_ALIGNMENT, CoordinationConfig, RadioConfig
from coordination.messages import (CoordinationMessage, CorruptMessageError, ForeignTeamError, MessageError,
                                   TruncatedMessageError, VersionMismatchError, decode, encode)
from coordination.positions import ideal_pose
from coordination.radio import Radio, RadioCounters
from coordination.roles import GOALKEEPER_PLAYER, Role
from coordination.utilities import RobotInput, utility, utility_rows
from coordination.shared_ball import SharedBall, fuse_ball
from coordination.world_model import WorldModel

__all__ = [
    "ANGLE_FACING", "ANGLE_GOAL_ALIGNMENT", "CoordinationConfig", "CoordinationMessage", "CorruptMessageError",
    "ForeignTeamError", "GOALKEEPER_PLAYER", "MessageError", "Radio", "RadioConfig", "RadioCounters",
    "RobotInput", "Role", "STRATEGIES", "SharedBall", "TruncatedMessageError", "VersionMismatchError",
    "WorldModel", "allocate", "decode", "encode", "fuse_ball", "get_strategy", "ideal_pose", "total_utility",
    "utility", "utility_rows",
]
