"""Configuration of the team coordination and of the radio, as frozen dataclasses.

Every field has a default; `__post_init__` raises ValueError naming the bad
field and its value; `from_dict` builds a config from a plain mapping (a TOML
table, a JSON object) and rejects unknown keys, naming them.

Units: metres, radians, seconds. Utilities are in "metres-equivalent": a
distance in metres times `w_distance` (1 by default), plus an angle in radians
times `w_angle` (metres per radian), plus the role exchange cost `rec`.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from typing import Any, Mapping, TypeVar

from coordination.roles import Role
from coordination.strategies import STRATEGY_NAMES

# The two readings of the paper's striker angle term "(θ_Ii−Net − θ_Ball−Net)"
# (docs/coordination.md, "The angle term").
ANGLE_GOAL_ALIGNMENT = "goal_alignment"  # (a) angle between robot→opponent goal and ball→opponent goal.
ANGLE_FACING = "facing"  # (b) the turn the robot needs to face the ball.
ANGLE_TERMS = (ANGLE_GOAL_ALIGNMENT, ANGLE_FACING)

# When a robot re-runs the allocation.
DECIDE_EVERY_MESSAGE = "every_message"  # Each round it sends or hears a message.
DECIDE_OWN_ROUND = "own_round"  # Only when it sends its own message.
DECIDE_ON = (DECIDE_EVERY_MESSAGE, DECIDE_OWN_ROUND)

_T = TypeVar("_T")


def _from_dict(cls: type[_T], d: Mapping[str, Any]) -> _T:
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(d) - names)
    if unknown:
        raise ValueError(f"{cls.__name__}: unknown key(s) {', '.join(map(repr, unknown))}; "
                         f"valid keys: {', '.join(sorted(names))}")
    return cls(**d)


def _check_number(owner: str, name: str, value: Any, *, low: float = 0.0, low_open: bool = False,
                  high: float = math.inf, high_open: bool = False) -> None:
    """Raise ValueError unless `value` is a finite real number in the given range."""
    ok = (isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)
          and (value > low if low_open else value >= low)
          and (value < high if high_open else value <= high))
    if not ok:
        lo = "(" if low_open else "["
        hi = ")" if high_open else "]"
        raise ValueError(f"{owner}.{name} must be a finite number in {lo}{low}, {high}{hi}, got {value!r}")


@dataclasses.dataclass(frozen=True)
class CoordinationConfig:
    """How a team allocates roles (paper §3) and keeps its global model.

    Attributes:
        strategy: allocation strategy by name: "switch" (the paper's greedy
            priority), "noswitch" (every field player a striker, the paper's
            baseline), "static" (roles by player number), "optimal" (Hungarian).
        w_distance: weight of every distance term (per metre).
        w_angle: weight of the striker's angle term (metres per radian). The
            paper adds distance and angle unweighted, hence 1.
        angle_term: which reading of the striker's angle term: "goal_alignment"
            (reading a, default) or "facing" (reading b). See `utilities.py`.
        rec: role exchange cost (metres-equivalent), added to a robot's utility
            for every role it does not hold now — the hysteresis. The paper
            gives no value. The default 0.6 m is about twice the error of a
            camera ball-distance estimate at 2–3 m plus the ball's wobble
            between two 5 Hz rounds: in 2-minute camera matches (seeds 0–2)
            it roughly halved the role switches of 0.3 m (about 20 a minute
            instead of 30) without costing goals, while a ball moved next to
            another robot still hands the striker role over within a round.
        lost_ball_distance: the ball distance (m) a robot counts for itself when it
            has not seen the ball for `ball_seen_timeout`; larger than the carpet's
            diagonal (~7.2 m) so that any robot that sees the ball is preferred.
        ball_seen_timeout: age (s) after which a robot's own ball estimate counts
            as lost.
        teammate_timeout: a teammate unheard for longer than this (s) leaves the
            allocation (penalised, dead); it rejoins when heard again. 4 s, chosen by
            the sweep 1.5 / 2.5 / 4 s under the bursty radio (docs/coordination.md,
            "The bursty radio"): 1.5 s is 7 missed rounds at 5 Hz, rare with 30 %
            independent loss but shorter than a third of the bursts of 8.
        message_rate_hz: how often each robot broadcasts (paper: 5 Hz).
        ball_age_tau: time constant (s) of the age weighting in the shared-ball
            fusion: an estimate's weight is confidence · exp(−age / tau).
        static_roles: roles of players 2, 3, 4, … under the "static" strategy, by
            name; players beyond the list are supporters.
        supporter_side_deadband: the supporter keeps its side of the field while
            the ball is within this |y| (m) of the centre line, so that it does
            not cross the field on every wobble of the ball.
        goalkeeper_distance: how far (m) in front of its goal centre the
            goalkeeper stands, on the line to the ball.
        striker_hold_bonus: an option beyond the paper (0 = off): metres-equivalent
            taken off the striker utility of the robot that holds the striker role
            now, on top of REC — B-Human's stability bonus for the current role
            holder. It steadies only the role that touches the ball and lets
            defender and supporter swap at the paper's REC.
        confirm_s: an option beyond the paper (0 = off; 0.25 s by default, chosen by the
            sweep 0 / 0.1 / 0.25 / 0.4 s in docs/coordination.md, "Open-play flicker
            against the 1-s handover"): seconds a robot waits,
            the allocation offering it the same new role all along, before it
            takes that role. The team's messages go out spread over the 0.2-s
            round, so right after the ball moves a robot decides on some rows that
            are new and some that are not; a wait of one round lets the rest arrive
            instead of acting on the mix (an explicit claim, confirmed).
        age_heard_rows: (off by default since the bursty-radio sweep) a row of the utility matrix counts its ball as seen as long
            ago as its message said plus the time since it was sent, so a robot
            unheard for `ball_seen_timeout` counts `lost_ball_distance`. False: as
            its message said only; the row stands until `teammate_timeout`. (With
            bursty loss the time since sending is mostly silence, not news.)
        own_row_delayed: a robot's own row is its newest message sent at least the
            radio's delivery delay ago (a running estimate from its teammates'
            messages): the one its teammates hold by now. With a late radio its
            freshest message would otherwise be a step ahead of theirs, and a
            handover would pass through two strikers or none. False (default): the
            last sent — measured better (burst40 radio, global, 90 s, seed 0: 77.1 %
            of the time one striker and 57 role changes/min with it on, 78.0 % and
            43/min off), so it stays an option.
        fusion_gate: metres; the shared ball fuses only the estimates within this
            distance of the youngest one (older ones far from it are of where the
            ball was before it moved). About a ball's travel in one 0.2-s round at
            the gait's pushes plus camera error at 2–3 m.
        team_ball_distance: a robot that has not seen the ball for
            `ball_seen_timeout` broadcasts its distance to its global model's
            ball (its teammates' sightings, flagged as such) instead of nothing;
            only when nobody knows the ball does it count `lost_ball_distance`.
            Off reproduces the step to `lost_ball_distance` (bench roles' diagnosis).
        own_role_as_sent: a robot's own row carries the role it broadcast with
            it, as its teammates see it, so robots holding the same messages
            compute the same allocation. Off: the role it holds now.
        decide_on: when a robot re-runs the allocation: "every_message" (each
            round it sends or hears a message) or "own_round" (only when it
            sends its own, 5 Hz).
        confirm_margin: with `confirm_s`, metres-equivalent (0 = off): a change of the
            striker taken at once, without the wait, when the allocation's striker beats
            every other field player's striker utility by at least this much and its ball
            row is at most `confirm_fresh_s` old (a clear and fresh choice, such as a ball put
            before one robot while the others say they lost it). The wait is kept for what
            it is for: near ties and rows not yet updated after the ball moved. 0.3 by default
            since session 9, with `confirm_range` and `search_restart` (docs/coordination.md,
            "The sixth round's options as defaults"); 0 gives the fifth round's wait always.
        confirm_fresh_s: seconds; see `confirm_margin`.
        confirm_range: with `confirm_margin`, metres (0 = off): the clear change is taken at once only
            when the new striker's row is of a ball at most this far from it. Near the ball a camera's
            range is good to a few centimetres; a far ball's range jumps by up to a metre with the
            trot's pitch (docs/camera_model.md, "The ball's range under the trot"), as much as the
            margin, so a far sighting's margin says little. 1.0 m, as `supersede_range`.
        confirm_given_up: with `confirm_s`: a change of the striker that follows the striker giving the
            ball up is taken at once, without the wait: the striker that no longer sees the ball itself
            yields at once, and a robot offered striker takes it at once when no teammate's row claims
            the role with a ball it saw itself (`WorldModel._given_up`). The wait is kept for swaps
            between robots that both see the ball, the open-play flicker it is for.
        striker_claim: (on by default) an explicit striker claim with a tie-break (beyond the paper): a robot the
            allocation makes striker while a teammate still claims the role in a message sent after
            its own claim should have reached that teammate (the teammate did not hear it: a loss
            burst) leaves the role to the older claim (ties: the lower player number) for as long as
            that teammate's run of claims lasts (`WorldModel._defer_to_claim`). With no loss the
            holder hears the claim and yields within `claim_grace_s`, so nothing changes.
        claim_grace_s: seconds, on top of twice the running estimate of the radio's delay: how long
            after its own claim went out a robot waits for a claimant's messages to show it heard.
        claim_deaf_s: seconds: the holder of the older claim defers to a younger claim still made this
            long after the grace: the younger claimant does not hear it (two rounds at 5 Hz).
        relay_rows: (an option beyond the paper, off by default) relayed rows, or gossip: each
            message carries, besides the sender's own row, the latest row it holds of each active
            teammate, with that row's sender and original send time (`coordination.messages`, the
            relay block; 229 bytes in a team of four against 63). A receiver keeps, per teammate,
            the newest row by original send time, heard directly or relayed; a relayed row counts
            as heard when a direct copy would have arrived (its send time plus the running delay
            estimate), so relaying never keeps a silent robot in the allocation longer than
            `teammate_timeout`. Relayed striker claims count for `striker_claim` as heard ones.
            Bursts of loss strike one link (sender → receiver) at a time, so a robot deaf to
            teammate A mostly still hears B, who heard A (docs/coordination.md, "Seventh round").
        supersede_range: metres (0 = off): a robot's own ball belief that it has not
            confirmed for `supersede_after` gives way to a teammate's sighting made after
            its own last one, farther than `fusion_gate` from it, by a teammate at most
            this far from the ball (near the ball a camera's estimate is good to a few
            centimetres: docs/camera_model.md). The ball has moved; without this a robot
            keeps a ball that vanished under its chin for `ball_seen_timeout`, and stays striker.
        supersede_after: seconds: how long the own belief must have gone unconfirmed
            before a teammate's sighting can supersede it (a few camera frames: a ball seen
            a frame ago is not given up for another robot's estimate).
        near_hold_m: metres (0 = off, the default): a robot that loses its own ball (refuted, given up or unseen)
            within this distance of it keeps broadcasting that last own sighting, with its true age
            and its distance grown by `near_hold_speed`, until `ball_seen_timeout` after it saw it,
            instead of its distance to the team ball; a teammate's newer sighting elsewhere
            (`supersede_range`, `fusion_gate`) ends the hold. A ball that close has most likely stayed
            close (under the chin, beside the chest), while the team ball is a far teammate's
            estimate: the striker's row jumped by 1-2 m and back, two role changes each time
            (docs/camera_model.md, "A ball near the robot"). The head still searches: the hold is
            in the row only. Off by default: measured at 0.5 m (bench variant `switch-near-hold`) it
            did not lower the open-play flicker below the re-anchoring's alone, and it kept a robot
            whose ball was put before a teammate striker until its next broadcast (held handover
            0.91 -> 1.01 s mean, 1.25 -> 1.44 s worst).
        near_hold_speed: m/s: how fast the held row's distance grows with the sighting's age: the
            p90 of how fast the distance between a robot and a ball it does not see, 0.1-0.5 m away,
            grew over 0.5 s in open play (0.26 m/s; p50 0.03, p99 2.2: kicks), docs/camera_model.md.
        centring_tracker: the brain's head puts the tracked ball in the middle of the picture
            from the neck's kinematics (`controllers.ball_gaze.CentringHeadTracker`), so a frame
            without it says the ball has gone. False: it aims as if the camera sat above the
            trunk's centre (`controllers.head.HeadTracker`), a ball near the feet low in the picture.
        search_glances: a robot that loses its ball looks straight ahead, near then far
            (`controllers.brain.GLANCES`), before its head scans. False: it scans at once.
        gaze_give_up: a robot whose own ball is lost and whose head looks at the team ball gives
            that spot up for the head after `refute_after_misses` frames that should have shown
            the ball there and did not (`controllers.brain.GAZE_REFUTED_S`). False: it keeps looking.
        glance_on_arrival: each of the search's first looks is held for its time from when the
            neck's encoders say the head got there (`controllers.brain.GLANCE_ARRIVED`), not from when
            it was asked for: a head coming from a side turn spent the near look travelling and
            blurred (docs/coordination.md, "Fifth round"). False: the clock starts at once.
        gaze_in_reach: the head looks at the team ball only while the pan can bring it to the
            picture's middle; a spot farther round (behind the robot) makes it search ahead
            instead of staring at the pan's limit. False: it looks that way regardless.
        search_restart: a searching robot whose team ball (its own or its teammates') has just gone
            starts its search over from the first look, near and straight ahead, instead of carrying on
            its sweep (`controllers.brain.Brain._restart_search`). False: the sweep carries on.
            On by default since session 9 (see `confirm_margin`).
            These six are head behaviours, not allocation; they live here because they were
            measured with the roles (docs/coordination.md, "Diagnosis").
    """

    strategy: str = "switch"
    w_distance: float = 1.0
    w_angle: float = 1.0
    angle_term: str = ANGLE_GOAL_ALIGNMENT
    rec: float = 0.6
    lost_ball_distance: float = 10.0
    ball_seen_timeout: float = 2.0
    teammate_timeout: float = 4.0
    message_rate_hz: float = 5.0
    ball_age_tau: float = 1.0
    static_roles: tuple[str, ...] = ("striker", "defender", "supporter")
    supporter_side_deadband: float = 0.2
    goalkeeper_distance: float = 0.25
    striker_hold_bonus: float = 0.0
    confirm_s: float = 0.25
    age_heard_rows: bool = False
    own_row_delayed: bool = False
    fusion_gate: float = 0.5
    team_ball_distance: bool = True
    own_role_as_sent: bool = True
    decide_on: str = DECIDE_EVERY_MESSAGE
    confirm_margin: float = 0.3
    confirm_fresh_s: float = 0.3
    confirm_range: float = 1.0
    confirm_given_up: bool = False
    striker_claim: bool = True
    claim_grace_s: float = 0.05
    claim_deaf_s: float = 0.4
    relay_rows: bool = False
    supersede_range: float = 1.0
    supersede_after: float = 0.2
    near_hold_m: float = 0.0
    near_hold_speed: float = 0.3
    centring_tracker: bool = True
    search_glances: bool = True
    gaze_give_up: bool = True
    glance_on_arrival: bool = True
    gaze_in_reach: bool = True
    search_restart: bool = True

    def __post_init__(self) -> None:
        owner = type(self).__name__
        if self.strategy not in STRATEGY_NAMES:
            raise ValueError(f"{owner}.strategy: unknown strategy {self.strategy!r}; "
                             f"valid strategies: {', '.join(STRATEGY_NAMES)}")
        if self.angle_term not in ANGLE_TERMS:
            raise ValueError(f"{owner}.angle_term: unknown reading {self.angle_term!r}; "
                             f"valid readings: {', '.join(ANGLE_TERMS)}")
        if self.decide_on not in DECIDE_ON:
            raise ValueError(f"{owner}.decide_on: unknown value {self.decide_on!r}; "
                             f"valid values: {', '.join(DECIDE_ON)}")
        for name in ("team_ball_distance", "own_role_as_sent", "age_heard_rows", "own_row_delayed",
                     "confirm_given_up", "striker_claim", "relay_rows", "centring_tracker", "search_glances",
                     "gaze_give_up", "glance_on_arrival", "gaze_in_reach", "search_restart"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{owner}.{name} must be true or false, got {getattr(self, name)!r}")
        for name in ("w_distance", "w_angle", "rec", "supporter_side_deadband", "striker_hold_bonus", "confirm_s",
                     "supersede_range", "supersede_after", "confirm_margin", "confirm_fresh_s", "confirm_range",
                     "claim_grace_s", "claim_deaf_s", "near_hold_m", "near_hold_speed"):
            _check_number(owner, name, getattr(self, name))
        for name in ("lost_ball_distance", "ball_seen_timeout", "teammate_timeout", "message_rate_hz",
                     "ball_age_tau", "goalkeeper_distance", "fusion_gate"):
            _check_number(owner, name, getattr(self, name), low_open=True)
        # Accept a list (TOML/JSON arrays) but store a tuple so the config stays hashable.
        roles = self.static_roles
        if isinstance(roles, str) or not isinstance(roles, (list, tuple)):
            raise ValueError(f"{owner}.static_roles must be a sequence of role names, got {roles!r}")
        for name in roles:
            if not isinstance(name, str) or Role.from_name(name) is Role.GOALKEEPER:
                raise ValueError(f"{owner}.static_roles: {name!r} is not a field role "
                                 f"(striker, defender, supporter)")
        object.__setattr__(self, "static_roles", tuple(roles))

    @property
    def message_period(self) -> float:
        """Seconds between two broadcasts of one robot."""
        return 1.0 / self.message_rate_hz

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "CoordinationConfig":
        """Build from a mapping of field names; unknown keys raise ValueError naming them."""
        return _from_dict(cls, d)

    def replace(self, **changes: Any) -> "CoordinationConfig":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)


@dataclasses.dataclass(frozen=True)
class RadioConfig:
    """The team radio: loss, burst loss, latency and jitter of every message copy.

    Loss follows a Gilbert two-state model per link (sender → receiver): in the
    bad state every copy is lost, in the good state none is. `loss` is the
    long-run fraction lost and `burst_length` the mean number of consecutive
    copies lost; `burst_length=0` means independent (Bernoulli) losses.

    Attributes:
        loss: long-run loss probability of one copy, in [0, 1].
        burst_length: mean burst length in messages; 0 (independent) or ≥ 1, and
            at least loss / (1 − loss) (a burst cannot be shorter than the
            gaps between bursts allow at that loss rate).
        latency_s: fixed delivery delay (s).
        jitter_s: extra delay, uniform in [0, jitter_s] (s); copies may overtake
            one another.
        corruption: probability that a delivered copy has one byte flipped in
            flight (the receiver must detect and drop it).
    """

    loss: float = 0.0  # Probability; a perfect radio unless asked.
    burst_length: float = 0.0  # Messages; 0 = independent losses.
    latency_s: float = 0.01  # Seconds; a UDP broadcast on the AIBO's 802.11b takes milliseconds.
    jitter_s: float = 0.005  # Seconds.
    corruption: float = 0.0  # Probability per delivered copy.

    def __post_init__(self) -> None:
        owner = type(self).__name__
        _check_number(owner, "loss", self.loss, high=1.0)
        _check_number(owner, "burst_length", self.burst_length)
        _check_number(owner, "latency_s", self.latency_s)
        _check_number(owner, "jitter_s", self.jitter_s)
        _check_number(owner, "corruption", self.corruption, high=1.0)
        if 0 < self.burst_length < 1:
            raise ValueError(f"{owner}.burst_length must be 0 (independent losses) or >= 1 message, "
                             f"got {self.burst_length!r}")
        if self.burst_length and 0 < self.loss < 1 and self.burst_length < self.loss / (1 - self.loss):
            raise ValueError(f"{owner}.burst_length={self.burst_length!r} is too short for loss={self.loss!r}: "
                             f"it must be at least loss/(1-loss) = {self.loss / (1 - self.loss):.3g}")

    @property
    def p_good_to_bad(self) -> float:
        """Per-copy probability that a link enters a loss burst (Gilbert model)."""
        if self.loss >= 1:
            return 1.0
        return self.loss / ((1 - self.loss) * self.burst_length)

    @property
    def p_bad_to_good(self) -> float:
        """Per-copy probability that a loss burst ends (Gilbert model): 1 / mean burst length."""
        return 0.0 if self.loss >= 1 else 1.0 / self.burst_length

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "RadioConfig":
        """Build from a mapping of field names; unknown keys raise ValueError naming them."""
        return _from_dict(cls, d)
