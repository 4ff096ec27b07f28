"""The per-robot player loop: observation in, servo targets and radio message out.

Placeholder until the gait and skills land: the robot stands in its home
posture and holds the role of its player number.
"""

from __future__ import annotations

import numpy as np

from arena.composer import home_posture
from controllers.observation import Action, Observation
from coordination.roles import Role

_STATIC = {1: Role.GOALKEEPER, 2: Role.STRIKER, 3: Role.DEFENDER}


class Brain:
    def __init__(self, team, player, team_size, coordination, perception, dims):
        self.team, self.player = team, player
        self._ctrl = np.array(home_posture().ctrl)

    def reset(self) -> None:
        pass

    def step(self, obs: Observation) -> Action:
        return Action(ctrl=self._ctrl, role=_STATIC.get(self.player, Role.SUPPORTER))
