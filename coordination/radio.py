"""The team radio: a lossy, delayed broadcast channel carrying message bytes.

Each team has its own channel: a message a robot sends is copied to every
teammate that joined the radio (not to the sender, not to the other team). Each
copy, independently per receiver:
- is lost according to the Gilbert burst-loss model of `RadioConfig` (one
  two-state chain per sender → receiver link);
- otherwise arrives `latency_s` + U(0, `jitter_s`) seconds later (copies may
  overtake one another), with one byte flipped with probability `corruption`.

`receive` hands a robot the copies due by `now`, decoded; a corrupt, truncated,
foreign-team or wrong-version copy is dropped and counted, never raised, and so
is a malformed relayed row inside an otherwise good copy (`dropped_relayed`).
All randomness comes from the numpy Generator given to the constructor, in a
fixed order (receivers by player number), so the same calls with the same seed
give the same deliveries.
"""

from __future__ import annotations

import dataclasses
import heapq

import numpy as np

from arena.dimensions import TEAMS
from coordination.config import RadioConfig
from coordination.messages import (CoordinationMessage, ForeignTeamError, MessageError, VersionMismatchError,
                                   decode, encode)
from coordination.roles import check_player


@dataclasses.dataclass
class RadioCounters:
    """What happened on one team's channel (or on all, summed).

    Attributes:
        sent: messages broadcast.
        copies: per-receiver copies put on the air (sent × teammates listening).
        lost: copies lost in the air.
        delivered: copies decoded and handed to their receiver.
        corrupted: copies damaged in flight by the `corruption` setting (these
            are then dropped as corrupt, unless the damage missed the checks).
        dropped_corrupt: copies dropped as corrupt or truncated.
        dropped_foreign: copies dropped because they came from another team.
        dropped_version: copies dropped because of another wire-format version.
        dropped_left: copies dropped because their receiver left the radio (a
            killed robot) before they arrived.
        in_flight: copies on the air when the counters were read.
        relayed: teammates' rows delivered inside delivered copies (`relay_rows`).
        dropped_relayed: relayed rows dropped as malformed from copies otherwise delivered
            (`CoordinationMessage.relay_dropped`).

    Every copy is accounted for once: copies = lost + delivered +
    dropped_corrupt + dropped_foreign + dropped_version + dropped_left +
    in_flight (`corrupted` counts some of them twice, by design).
    """

    sent: int = 0
    copies: int = 0
    lost: int = 0
    delivered: int = 0
    corrupted: int = 0
    dropped_corrupt: int = 0
    dropped_foreign: int = 0
    dropped_version: int = 0
    dropped_left: int = 0
    in_flight: int = 0
    relayed: int = 0
    dropped_relayed: int = 0

    @property
    def loss_rate(self) -> float:
        """Fraction of copies lost in the air (0 when nothing was sent)."""
        return self.lost / self.copies if self.copies else 0.0

    def __add__(self, other: "RadioCounters") -> "RadioCounters":
        return RadioCounters(*(getattr(self, f.name) + getattr(other, f.name) for f in dataclasses.fields(self)))

    def as_dict(self) -> dict[str, int]:
        """The counters as a plain dict (for summary.json). The two relay counters are left out
        while both are 0 (no relayed rows on this channel), so that a match without
        `relay_rows` writes the summary it wrote before the option existed."""
        out = dataclasses.asdict(self)
        if not (self.relayed or self.dropped_relayed):
            del out["relayed"], out["dropped_relayed"]
        return out


class Radio:
    """The radio of a match: per-team broadcast channels with loss, bursts, latency, jitter.

    Args:
        config: loss and delay settings.
        rng: the only source of randomness (`numpy.random.default_rng(seed)`).

    Usage: every robot `join`s once; each message round a robot `send`s its
    message; each control tick (or round) a robot `receive`s what arrived.
    """

    def __init__(self, config: RadioConfig, rng: np.random.Generator):
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"Radio needs a numpy.random.Generator, got {type(rng).__name__}")
        self.config = config
        self._rng = rng
        self._members: dict[str, list[int]] = {}  # Team → sorted player numbers listening.
        self._queues: dict[tuple[str, int], list[tuple[float, int, bytes]]] = {}  # Receiver → heap.
        self._gone: set[tuple[str, int]] = set()  # Receivers that left (killed robots): copies to them are dropped.
        self._link_bad: dict[tuple[str, int, int], bool] = {}  # (team, sender, receiver) → in a loss burst.
        self._counters: dict[str, RadioCounters] = {}
        self._order = 0  # Tie-breaker that keeps heap order deterministic for equal delivery times.

    def reconfigure(self, **changes) -> None:
        """Change some settings (`RadioConfig` fields) from now on; a bad value raises ValueError."""
        self.config = dataclasses.replace(self.config, **changes)

    def join(self, team: str, player: int) -> None:
        """Make (team, player) a receiver on its team's channel."""
        if team not in TEAMS:
            raise ValueError(f"team must be one of {TEAMS}, got {team!r}")
        check_player(player)
        members = self._members.setdefault(team, [])
        if player not in members:
            members.append(player)
            members.sort()
        self._queues.setdefault((team, player), [])
        self._counters.setdefault(team, RadioCounters())

    def leave(self, team: str, player: int) -> None:
        """(team, player) stops listening (a killed robot): copies on their way to it are dropped and
        counted as `dropped_left`, and so is every copy sent to it from now on.

        Its teammates do not know it is gone, so they still transmit to it: each copy still takes its
        loss, corruption and delay draws, and nothing else in the match changes because one robot
        stopped listening."""
        if (team, player) in self._queues:
            self._counters.setdefault(team, RadioCounters()).dropped_left += len(self._queues[team, player])
            self._queues[team, player].clear()
        self._gone.add((team, player))

    def send(self, message: CoordinationMessage, now: float) -> None:
        """Encode and broadcast `message` to its sender's teammates at game time `now`."""
        self.send_bytes(encode(message), message.team, message.sender, now)

    def send_bytes(self, payload: bytes, team: str, sender: int, now: float) -> None:
        """Broadcast raw bytes from (team, sender) to its listening teammates."""
        cfg = self.config
        rng = self._rng
        counters = self._counters.setdefault(team, RadioCounters())
        counters.sent += 1
        for receiver in self._members.get(team, ()):
            if receiver == sender:
                continue
            counters.copies += 1
            if self._lost((team, sender, receiver)):
                counters.lost += 1
                continue
            data = payload
            if cfg.corruption and rng.random() < cfg.corruption and data:
                data = self._flip_byte(data)
                counters.corrupted += 1
            delay = cfg.latency_s + (cfg.jitter_s * rng.random() if cfg.jitter_s else 0.0)
            if (team, receiver) in self._gone:
                counters.dropped_left += 1
                continue
            self._push((team, receiver), now + delay, data)

    def inject(self, payload: bytes, team: str, receiver: int, deliver_at: float) -> None:
        """Put raw bytes straight into one receiver's queue (tests, interference); no loss, not counted as sent."""
        self._counters.setdefault(team, RadioCounters())
        self._push((team, receiver), deliver_at, bytes(payload))

    def receive(self, team: str, player: int, now: float) -> list[CoordinationMessage]:
        """The valid messages due for (team, player) by `now`, in arrival order; bad copies are counted and dropped."""
        queue = self._queues.get((team, player))
        if not queue:
            return []
        counters = self._counters[team]
        out: list[CoordinationMessage] = []
        while queue and queue[0][0] <= now:
            _, _, data = heapq.heappop(queue)
            try:
                out.append(decode(data, expected_team=team))
            except ForeignTeamError:
                counters.dropped_foreign += 1
                continue
            except VersionMismatchError:
                counters.dropped_version += 1
                continue
            except MessageError:  # Corrupt or truncated: decode raises nothing else.
                counters.dropped_corrupt += 1
                continue
            counters.delivered += 1
            counters.relayed += len(out[-1].relayed)
            counters.dropped_relayed += out[-1].relay_dropped
        return out

    def counters(self, team: str | None = None) -> RadioCounters:
        """A copy of one team's counters, or of all teams' summed when `team` is None."""
        if team is not None:
            in_flight = sum(len(q) for (t, _), q in self._queues.items() if t == team)
            return dataclasses.replace(self._counters.get(team, RadioCounters()), in_flight=in_flight)
        total = RadioCounters()
        for t in list(self._counters):
            total = total + self.counters(t)
        return total

    def in_flight(self) -> int:
        """Copies on the air, not yet received."""
        return sum(len(q) for q in self._queues.values())

    def _push(self, key: tuple[str, int], deliver_at: float, data: bytes) -> None:
        self._order += 1
        heapq.heappush(self._queues.setdefault(key, []), (deliver_at, self._order, data))

    def _lost(self, link: tuple[str, int, int]) -> bool:
        cfg = self.config
        if cfg.loss <= 0.0:
            return False
        if cfg.loss >= 1.0:
            return True
        u = self._rng.random()
        if not cfg.burst_length:
            return u < cfg.loss
        bad = self._link_bad.get(link)
        if bad is None:
            bad = u < cfg.loss  # First copy on the link: the chain's stationary distribution.
        elif bad:
            bad = u >= cfg.p_bad_to_good
        else:
            bad = u < cfg.p_good_to_bad
        self._link_bad[link] = bad
        return bad

    def _flip_byte(self, data: bytes) -> bytes:
        k = int(self._rng.integers(len(data)))
        flipped = bytearray(data)
        flipped[k] ^= int(self._rng.integers(1, 256))
        return bytes(flipped)
