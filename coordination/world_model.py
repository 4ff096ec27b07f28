"""Each robot's global model of its team (paper §3), and its own role decision.

A `WorldModel` belongs to one robot. It holds:
- the robot's own state (pose, own ball estimate), set from its own perception;
- each teammate's latest message and when it was received;
- the active set: itself plus every teammate heard within `teammate_timeout`
  (a penalised or dead robot leaves the allocation and comes back when heard again);
- a shared ball fused from everyone's estimates, weighted by confidence and age.

`decide(now)` runs the configured strategy on this robot's own model and
returns the role it takes. Every robot decides for itself: with losses or delays
two robots may disagree (two strikers, none); `last_assignment` is the whole
allocation this robot computed, so the match can measure disagreement.

Clock: game time, shared by all robots (the simulator's), so a teammate's ball
age now is its broadcast age plus the time since its send time.
"""

from __future__ import annotations

import collections
import dataclasses
import math

from arena.dimensions import DEFAULT_FIELD, FieldDimensions
from coordination.allocation import Assignment, allocate
from coordination.config import CoordinationConfig
from coordination.messages import MAX_RELAYED, CoordinationMessage, decode, encode
from coordination.positions import ideal_pose, supporter_side
from coordination.roles import Role, check_player
from coordination.roles import FIELD_ROLES
from coordination.shared_ball import SharedBall, fuse_ball, pose_trust
from coordination.striker_claim import claimant
from coordination.utilities import Point, Pose, RobotInput, effective_ball_distance, utility

_SEQ_HALF = 1 << 31  # Serial-number arithmetic on uint32 sequence numbers.
_TIME_EPS = 1e-9  # Seconds; slack when comparing scheduled game times.
_SENT_KEPT = 8  # Own messages kept for the delayed own row: 1.6 s at 5 Hz.
_DELAY_GAIN = 0.1  # Weight of each heard message in the running delivery-delay estimate.
_DELAY_MAX = 1.0  # Seconds: a message later than this says more about loss than about delay.


@dataclasses.dataclass(slots=True)
class _Heard:
    message: CoordinationMessage
    received_at: float
    # Send time of the first message of the sender's current run of striker claims, as heard
    # (None while its newest message claims no striker): how long it has held the role.
    claim_since: float | None = None


def _newer(a: CoordinationMessage, b: CoordinationMessage) -> bool:
    """Whether `a` is newer than `b` from the same sender.

    Send time decides (a rebooted robot restarts its sequence numbers, not the
    game clock); at equal send times, the sequence number in serial arithmetic.
    """
    if a.send_time != b.send_time:
        return a.send_time > b.send_time
    return 0 < (a.seq - b.seq) % (1 << 32) < _SEQ_HALF


class WorldModel:
    """One robot's model of its team, and its role decision.

    Args:
        team: "blue" or "red".
        player: this robot's player number (1 = goalkeeper).
        config: coordination settings (strategy, weights, REC, timeouts, rate).
        field: field dimensions.
        send_phase: offset (s) of this robot's broadcast schedule, to spread the
            team's messages over the 0.2 s round if wanted.

    Per robot, each control tick: `update_own(...)` from perception; if
    `broadcast_due(now)`, `radio.send(model.make_message(now), now)`; feed
    every received message to `ingest`; on each round `decide(now)` gives the
    role and `target_pose(now)` where to go.
    """

    def __init__(self, team: str, player: int, config: CoordinationConfig | None = None,
                 field: FieldDimensions = DEFAULT_FIELD, send_phase: float = 0.0):
        self.team = team
        self.player = check_player(player)
        self.config = CoordinationConfig() if config is None else config
        self.field = field
        self.role: Role | None = None
        self.last_assignment: Assignment = {}
        self._heard: dict[int, _Heard] = {}
        self._own_time: float | None = None
        self._own_pose: Pose = (0.0, 0.0, 0.0)
        self._own_ball: Point | None = None
        self._own_ball_age = math.inf
        self._own_ball_conf = 0.0
        self._own_ball_distance = math.inf
        self._own_pose_std = (0.0, 0.0)  # Self-localisation's position (m) and heading (rad) std.
        self._seq = 0
        self._last_sent: CoordinationMessage | None = None
        self._sent: collections.deque[CoordinationMessage] = collections.deque(maxlen=_SENT_KEPT)
        self._delay = 0.0  # Seconds: running estimate of how late teammates' messages arrive.
        self._next_send = float(send_phase)
        self._supporter_side: int | None = None
        self._pending: Role | None = None  # A role the allocation offers, not yet confirmed (`confirm_s`).
        self._refuted: tuple[float, Point] | None = None  # (game time, point): the ball was seen not to be there.
        self._pending_since = 0.0
        self._row_ages: dict[int, float] = {}  # Ball age of each row of the last `robot_inputs`, by player.
        self._claim_since: float | None = None  # Send time of its first message of its current striker claim.
        self._deferred: tuple[int, float] | None = None  # (player, claim_since): a claim it defers to.
        # (game time seen, point, distance, confidence) of its last own ball sighting: the near-ball
        # hold (`near_hold_m`).
        self._last_sighting: tuple[float, Point, float, float] | None = None

    # --- own state -------------------------------------------------------------------------------

    def update_own(self, now: float, pose: Pose, ball: Point | None = None, ball_age: float = 0.0,
                   ball_confidence: float | None = None, ball_distance: float | None = None,
                   pose_std: tuple[float, float] | None = None) -> None:
        """Record this robot's own pose and own ball estimate at game time `now`.

        `ball_age` is how long ago the robot last saw the ball (0 when it sees it
        now); `ball_confidence` defaults to 1 with a ball and 0 without;
        `ball_distance` defaults to the distance from `pose` to `ball` (pass the
        perceived range instead if perception gives one).
        """
        self._own_time = now
        self._own_pose = (float(pose[0]), float(pose[1]), float(pose[2]))
        if pose_std is not None:  # Broadcast with the pose (message version 3).
            self._own_pose_std = (float(pose_std[0]), float(pose_std[1]))
        if ball is None:
            self._own_ball, self._own_ball_age, self._own_ball_conf = None, math.inf, 0.0
            self._own_ball_distance = math.inf
            return
        self._own_ball = (float(ball[0]), float(ball[1]))
        self._own_ball_age = float(ball_age)
        self._own_ball_conf = 1.0 if ball_confidence is None else float(ball_confidence)
        self._own_ball_distance = (math.hypot(ball[0] - pose[0], ball[1] - pose[1])
                                   if ball_distance is None else float(ball_distance))
        if math.isfinite(self._own_ball_age):
            self._last_sighting = (now - self._own_ball_age, self._own_ball, self._own_ball_distance,
                                   self._own_ball_conf)

    def held_ball(self, now: float) -> tuple[Point, float, float, float] | None:
        """The near-ball hold (`near_hold_m`): (point, age, distance, confidence) of the last own sighting that this
        robot broadcasts while it has no ball of its own, or None. The distance grows by
        `near_hold_speed` a second of the sighting's age; a teammate's newer sighting elsewhere
        (`fresher_sighting`) ends the hold, and so does `ball_seen_timeout`."""
        cfg = self.config
        last = self._last_sighting
        if cfg.near_hold_m <= 0.0 or last is None or self._own_ball is not None:
            return None
        seen_at, point, distance, confidence = last
        age = now - seen_at
        if not distance <= cfg.near_hold_m or not age <= cfg.ball_seen_timeout:
            return None
        if self.fresher_sighting(now, point, seen_at) is not None:
            self._last_sighting = None  # The ball has moved: the hold is over for good.
            return None
        return point, age, distance + cfg.near_hold_speed * age, confidence

    def _own_age(self, now: float) -> float:
        if self._own_ball is None or self._own_time is None:
            return math.inf
        return self._own_ball_age + max(0.0, now - self._own_time)

    # --- radio -----------------------------------------------------------------------------------

    def broadcast_due(self, now: float) -> bool:
        """Whether this robot's next 5 Hz broadcast is due at `now`."""
        return now + _TIME_EPS >= self._next_send

    def make_message(self, now: float) -> CoordinationMessage:
        """This robot's message for `now` (own pose, own ball, own role); advances the schedule and sequence."""
        if self._own_time is None:
            raise RuntimeError(f"player {self.player}: update_own() before make_message()")
        period = self.config.message_period
        # Keep a steady 5 Hz grid; if the caller fell behind, restart the grid from now.
        self._next_send = self._next_send + period if now < self._next_send + period else now + period
        age = self._own_age(now)
        ball, distance, conf, team_ball = self._own_ball, self._own_ball_distance, self._own_ball_conf, False
        held = self.held_ball(now)
        if held is not None:
            ball, age, distance, conf = held
        elif self.config.team_ball_distance and not age <= self.config.ball_seen_timeout:
            # Lost sight of the ball: tell the distance to the ball of this robot's global model
            # (its teammates' sightings), as old as they are, instead of "lost" — a robot that
            # merely looked away would otherwise jump from its real distance to
            # `lost_ball_distance` and back, and every jump bigger than REC reshuffles the roles.
            shared = self._fused(now, include_own=False)
            if shared is not None:
                ball, age, conf, team_ball = shared.position, shared.age, shared.confidence, True
                distance = math.hypot(ball[0] - self._own_pose[0], ball[1] - self._own_pose[1])
        msg = CoordinationMessage(
                team=self.team, sender=self.player, seq=self._seq, send_time=now, pose=self._own_pose,
                ball=ball, ball_age=age if ball is not None else math.inf,
                ball_confidence=conf, ball_distance=distance, role=self.role, team_ball=team_ball,
                pose_std=self._own_pose_std[0], heading_std=self._own_pose_std[1],
                relayed=self._relayed(now) if self.config.relay_rows else ())
        self._seq = (self._seq + 1) % (1 << 32)
        if self.role is not Role.STRIKER:
            self._claim_since = None
        elif self._claim_since is None:
            self._claim_since = now
        # Its own row is the message as teammates decode it (float32 on the wire), so that a
        # near-tie cannot fall one way here and the other way there.
        sent = decode(encode(msg))
        self._last_sent = dataclasses.replace(sent, relayed=()) if sent.relayed else sent
        self._sent.append(self._last_sent)
        return msg

    def ingest(self, message: CoordinationMessage, now: float) -> bool:
        """Take a teammate's message received at `now`; False when nothing in it was taken (own, other
        team, not newer). With `relay_rows`, the teammates' rows it relays are taken too, each when
        newer by its original send time than the row held of that teammate (`_take`)."""
        if message.team != self.team or message.sender == self.player:
            return False
        taken = self._take(message, now)
        if taken:
            # The radio delays this robot's messages about as much as its teammates': learn by how much.
            late = max(0.0, now - message.send_time)
            self._delay += _DELAY_GAIN * (min(late, _DELAY_MAX) - self._delay)
        if self.config.relay_rows:
            for row in message.relayed:
                if row.team == self.team and row.sender != self.player:
                    # Heard when a direct copy would have come: relaying never keeps a silent
                    # teammate in the allocation past `teammate_timeout` after it last spoke.
                    taken |= self._take(row, min(now, row.send_time + self._delay))
        return taken

    def _take(self, message: CoordinationMessage, received_at: float) -> bool:
        """Keep `message` as its sender's row if it is newer than the row held (by send time, then
        sequence); False if not. Relayed rows of its own are not kept with it."""
        prev = self._heard.get(message.sender)
        if prev is not None and not _newer(message, prev.message):
            return False
        if message.relayed:
            message = dataclasses.replace(message, relayed=())
        claim = None
        if message.role is Role.STRIKER:
            claim = prev.claim_since if prev is not None and prev.claim_since is not None else message.send_time
        if prev is not None:
            received_at = max(received_at, prev.received_at)
        self._heard[message.sender] = _Heard(message, received_at, claim)
        return True

    def _relayed(self, now: float) -> tuple[CoordinationMessage, ...]:
        """The rows this robot relays (`relay_rows`): its active teammates' latest, by player
        number; the `MAX_RELAYED` newest by send time when it holds more."""
        rows = list(self.teammates(now).values())
        if len(rows) > MAX_RELAYED:
            rows = sorted(sorted(rows, key=lambda m: m.send_time, reverse=True)[:MAX_RELAYED],
                          key=lambda m: m.sender)
        return tuple(rows)

    def _own_row_message(self, now: float) -> CoordinationMessage:
        """The newest own message the teammates can hold by `now`: sent at least the radio's
        delay ago (`own_row_delayed`), else the last one sent."""
        if self.config.own_row_delayed:
            for m in reversed(self._sent):
                if m.send_time <= now - self._delay + _TIME_EPS:
                    return m
        return self._last_sent

    # --- the model -------------------------------------------------------------------------------

    def teammates(self, now: float) -> dict[int, CoordinationMessage]:
        """Latest message of each teammate heard within `teammate_timeout` of `now`, by player number."""
        limit = now - self.config.teammate_timeout
        return {p: h.message for p, h in sorted(self._heard.items()) if h.received_at >= limit}

    def active_players(self, now: float) -> tuple[int, ...]:
        """Player numbers in this robot's allocation at `now`: itself and its active teammates."""
        return tuple(sorted({self.player, *self.teammates(now)}))

    def robot_inputs(self, now: float) -> list[RobotInput]:
        """The rows of the utility matrix at `now`: this robot and each active teammate."""
        if self._own_time is None:
            raise RuntimeError(f"player {self.player}: update_own() before decide()")
        cfg = self.config
        if self._last_sent is not None:
            # Its own row as it broadcast it (docs/coordination.md, "Utilities": D(i, ball) is robot
            # i's own ball distance as it broadcast it), so that teammates who heard the same messages compute the same
            # matrix and agree; the role in it is the one it held when it sent.
            m = self._own_row_message(now)
            age = self._row_age(m, now)
            # With the role it broadcast, too: a teammate holding this message applies REC to the
            # role written in it, so this robot must as well, or the two compute different matrices
            # until its next message (`config.own_role_as_sent`).
            role = m.role if cfg.own_role_as_sent else self.role
            rows = [RobotInput(self.player, m.pose, effective_ball_distance(m.ball_distance, age, cfg),
                               m.ball if age <= cfg.ball_seen_timeout else None, role)]
            ages = {self.player: age if not m.team_ball else math.inf}
        else:
            age = self._own_age(now)
            fresh = age <= cfg.ball_seen_timeout
            rows = [RobotInput(self.player, self._own_pose,
                               effective_ball_distance(self._own_ball_distance, age, cfg),
                               self._own_ball if fresh else None, self.role)]
            ages = {self.player: age}
        for p, m in self.teammates(now).items():
            age = self._row_age(m, now)
            fresh = age <= cfg.ball_seen_timeout
            rows.append(RobotInput(p, m.pose, effective_ball_distance(m.ball_distance, age, cfg),
                                   m.ball if fresh else None, m.role))
            ages[p] = age if not m.team_ball else math.inf
        self._row_ages = ages
        return rows

    def _row_age(self, m: CoordinationMessage, now: float) -> float:
        """Age of the ball in a row of the utility matrix: as broadcast, plus the time since
        (`age_heard_rows`), or as broadcast only — a row then stands as sent until its robot
        leaves the allocation (`teammate_timeout`)."""
        if self.config.age_heard_rows:
            return m.ball_age + max(0.0, now - m.send_time)
        return m.ball_age

    def shared_ball(self, now: float) -> SharedBall | None:
        """The team's ball fused from this robot's and its active teammates' estimates; None if nobody has one."""
        return self._fused(now, include_own=True)

    def refute(self, now: float, point: Point) -> None:
        """This robot looked at `point` at `now` and the ball was not there: sightings of it
        there made before `now` (its teammates', heard late) no longer count in the shared ball."""
        self._refuted = (float(now), (float(point[0]), float(point[1])))

    def fresher_sighting(self, now: float, point: Point, seen_at: float) -> Point | None:
        """A teammate's own sighting, made after game time `seen_at`, by a teammate within
        `supersede_range` of it, and farther than `fusion_gate` from `point`: evidence that the
        ball this robot last saw at `point` has moved (`supersede_range`). None if there is none."""
        cfg = self.config
        if cfg.supersede_range <= 0.0:
            return None
        for m in self.teammates(now).values():
            if m.ball is None or m.team_ball or not m.ball_distance <= cfg.supersede_range:
                continue
            if m.send_time - m.ball_age <= seen_at:
                continue
            if math.hypot(m.ball[0] - point[0], m.ball[1] - point[1]) > cfg.fusion_gate:
                return m.ball
        return None

    def _fused(self, now: float, include_own: bool) -> SharedBall | None:
        cfg = self.config
        estimates = []
        if include_own and self._own_ball is not None:
            estimates.append((self._own_ball, self._own_age(now), self._own_ball_conf))
        refuted = self._refuted
        for m in self.teammates(now).values():
            # A teammate's team ball is an echo of sightings this robot hears itself: left out.
            if m.ball is None or m.team_ball:
                continue
            age = m.ball_age + max(0.0, now - m.send_time)
            if (refuted is not None and now - age <= refuted[0]
                    and math.hypot(m.ball[0] - refuted[1][0], m.ball[1] - refuted[1][1]) <= cfg.fusion_gate):
                continue  # Seen there before this robot saw it was not there.
            estimates.append((m.ball, age, m.ball_confidence * pose_trust(m)))
        return fuse_ball(estimates, cfg.ball_seen_timeout, cfg.ball_age_tau, cfg.fusion_gate)

    # --- decisions -------------------------------------------------------------------------------

    def decide(self, now: float) -> Role:
        """Allocate roles from this robot's model at `now` and take its own; returns it.

        With `confirm_s` > 0 a new role is taken only once the allocation has given it
        for that long (the news of a change has reached every robot by then); the
        allocation computed is in `last_assignment` either way.
        """
        rows = self.robot_inputs(now)
        self.last_assignment = allocate(rows, self.config, self.field)
        proposed = self.last_assignment[self.player]
        if proposed is Role.STRIKER:
            q = self._defer_to_claim(now)
            if q is not None and q in self.last_assignment:
                # The claimant keeps the striker role; this robot takes the one the allocation gave it.
                proposed = self.last_assignment[q]
                self.last_assignment = {**self.last_assignment, q: Role.STRIKER, self.player: proposed}
        else:
            self._deferred = None
        wait = self.config.confirm_s
        if (wait > 0.0 and self.role is not None and proposed is not self.role
                and not self._clear_striker(rows, proposed) and not self._given_up(now, rows, proposed)):
            # The wait is for the striker's change: an offer of defender, then supporter, then
            # defender again is one offer to leave striker (or to stay off it), and its clock runs on.
            # Restarting it at every other role offered kept a kick-off's three strikers for 1 s.
            if self._pending is None or (self._pending is Role.STRIKER) != (proposed is Role.STRIKER):
                self._pending_since = now
            self._pending = proposed
            if now - self._pending_since < wait - _TIME_EPS:
                return self.role
        self._pending = None
        self.role = proposed
        return self.role

    def _defer_to_claim(self, now: float) -> int | None:
        """The teammate whose striker claim this robot defers to (`striker_claim`), or None:
        see `striker_claim.claimant`."""
        if not self.config.striker_claim:
            return None
        claims = {q: (h.claim_since, h.message.send_time) for q, h in self._heard.items()
                  if h.claim_since is not None and h.received_at >= now - self.config.teammate_timeout}
        q, self._deferred = claimant(claims, self.player, self._claim_since, self._deferred,
                                     2.0 * self._delay + self.config.claim_grace_s, self.config.claim_deaf_s)
        return q

    def _given_up(self, now: float, rows: list[RobotInput], proposed: Role) -> bool:
        """Whether a change to or from striker follows the striker giving the ball up, so it is taken
        without `confirm_s`'s wait (`confirm_given_up`): this robot, the striker, no longer sees the
        ball itself; or it is offered striker and no teammate's row claims the role with a ball it
        saw itself within `ball_seen_timeout`. A swap between two robots that both see the ball
        (the marginal case the wait is for) still waits; so do defender/supporter swaps."""
        cfg = self.config
        if not cfg.confirm_given_up:
            return False
        if self.role is Role.STRIKER:
            return not self._own_age(now) <= cfg.ball_seen_timeout
        if proposed is not Role.STRIKER:
            return False
        # A team-ball row's age is inf in `_row_ages` (`robot_inputs`): it saw no ball itself.
        return not any(r.role is Role.STRIKER and self._row_ages.get(r.player, math.inf) <= cfg.ball_seen_timeout
                       for r in rows if r.player != self.player)

    def _clear_striker(self, rows: list[RobotInput], proposed: Role) -> bool:
        """Whether a change to or from striker is clear enough to take without `confirm_s`'s wait
        (`confirm_margin`): the allocation's striker beats every other field player by the margin
        and its ball row is fresh (its own sighting, at most `confirm_fresh_s` old) and, with
        `confirm_range`, of a ball near it."""
        cfg = self.config
        if cfg.confirm_margin <= 0.0 or Role.STRIKER not in (proposed, self.role):
            return False
        striker = next((p for p, r in self.last_assignment.items() if r is Role.STRIKER), None)
        if striker is None or not self._row_ages.get(striker, math.inf) <= cfg.confirm_fresh_s:
            return False
        field = [r for r in rows if self.last_assignment.get(r.player) in FIELD_ROLES]
        best = next(r for r in field if r.player == striker)
        if cfg.confirm_range > 0.0 and not best.ball_distance <= cfg.confirm_range:
            return False  # A far ball's range is not sure enough for the margin to mean much.
        others = [utility(r, Role.STRIKER, cfg, self.field) for r in field if r.player != striker]
        return not others or min(others) - utility(best, Role.STRIKER, cfg, self.field) >= cfg.confirm_margin

    def target_pose(self, now: float) -> Pose:
        """Where this robot's current role wants it (team frame): see `positions.ideal_pose`.

        The striker aims at its own ball estimate while fresh, else at the shared
        ball; the other roles place themselves from the shared ball.
        """
        role = self.role if self.role is not None else self.decide(now)
        ball: Point | None = None
        if role is Role.STRIKER and self._own_ball is not None and self._own_age(now) <= self.config.ball_seen_timeout:
            ball = self._own_ball
        else:
            shared = self.shared_ball(now)
            ball = shared.position if shared is not None else None
        side = None
        if role is Role.SUPPORTER:
            side = supporter_side(0.0 if ball is None else ball[1], self._supporter_side,
                                  self.config.supporter_side_deadband)
            self._supporter_side = side
        return ideal_pose(role, ball, self.field, self.config, side)
