"""One match of an experiment — `MatchJob` — and the functions that play one.

A job names its place in the results store (experiment, key, match index)
and carries the whole configuration, seed included, so a worker process needs
nothing else. Jobs are frozen: they travel to worker processes by pickling
and are compared when an experiment resumes.

Seeds follow a paired design: match i of every strategy gets seed
`base_seed + i`, so strategy A's match i and strategy B's match i start from the
same random state and differ only by the strategy.
"""

from __future__ import annotations

import dataclasses
import os
import time
from typing import Any, Callable

from switchsim.config import Config

Summary = dict[str, Any]
PlayFn = Callable[["MatchJob"], Summary]


@dataclasses.dataclass(frozen=True)
class MatchJob:
    """One match to play and where its result goes.

    Attributes:
      experiment: the experiment's name in the store ("table1", "versus", …).
      key: what is compared: a strategy ("switch"), or a pairing ("switch-vs-noswitch").
      index: the match's number within its key, from 0.
      config: the whole configuration of the match (its `match.seed` is `seed`).
    """

    experiment: str
    key: str
    index: int
    config: Config

    def __post_init__(self):
        if not self.experiment or not self.key:
            raise ValueError(f"a job needs an experiment and a key, got {self.experiment!r}, {self.key!r}")
        if not isinstance(self.index, int) or self.index < 0:
            raise ValueError(f"job index={self.index!r} must be a non-negative integer")

    @property
    def seed(self) -> int:
        return self.config.match.seed

    @property
    def ident(self) -> tuple[str, str, int]:
        """The store's unique key: (experiment, key, match index)."""
        return (self.experiment, self.key, self.index)

    def label(self) -> str:
        return f"{self.experiment} {self.key} match {self.index + 1} (seed {self.seed})"


def paired_seed(base_seed: int, index: int) -> int:
    """Seed of match `index` of every strategy: the same across strategies (paired design)."""
    return base_seed + index


def play_match(job: MatchJob) -> Summary:
    """Play the job's configuration as one ordinary match; its `match.run` summary."""
    from switchsim import match  # Imported in the worker: the parent need not load MuJoCo.

    return match.run(job.config, out_dir=None, progress=False)


def timed(play: PlayFn, job: MatchJob) -> tuple[Summary, float]:
    """Run `play(job)` and measure its wall time, seconds. This is what a worker executes."""
    # Workers render head cameras offscreen: EGL unless the caller chose otherwise.
    os.environ.setdefault("MUJOCO_GL", "egl")
    start = time.perf_counter()
    summary = play(job)
    return summary, time.perf_counter() - start
