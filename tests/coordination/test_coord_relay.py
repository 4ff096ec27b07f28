"""Relayed rows (`[coordination] relay_rows`, docs/coordination.md, "Seventh round"): the wire
format's relay block, the radio's counters, the world model's newest-row rule, agreement and
determinism."""

import dataclasses
import math
import struct
import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coordination.config import CoordinationConfig, RadioConfig
from coordination.messages import (FLAG_RELAYED, MAX_RELAYED, ROW_SIZE, SIZE, CoordinationMessage,
                                   CorruptMessageError, MessageError, TruncatedMessageError, decode, encode)
from coordination.radio import Radio
from coordination.roles import Role
from coordination.world_model import WorldModel

S, D, P, G = Role.STRIKER, Role.DEFENDER, Role.SUPPORTER, Role.GOALKEEPER
RELAY = CoordinationConfig(relay_rows=True)
ROW0 = SIZE - 3  # Where the first relayed row starts: the fixed part less its CRC, then the count byte.


def row(sender, t, pose=(0.5, -0.25, 0.75), ball=(1.0, 0.5), role=D, seq=None, team="blue", age=0.25):
    return CoordinationMessage(team=team, sender=sender, seq=int(t * 5) if seq is None else seq, send_time=t,
                               pose=pose, ball=ball, ball_age=age if ball is not None else math.inf,
                               ball_confidence=0.5 if ball is not None else 0.0,
                               ball_distance=1.25 if ball is not None else math.inf, role=role)


def relaying(sender=2, t=10.0, rows=()):
    return dataclasses.replace(row(sender, t, role=S), relayed=tuple(rows))


def _recrc(body: bytes) -> bytes:
    return body + struct.pack("<I", zlib.crc32(body))


# --- the wire format ------------------------------------------------------------------------------

def test_relayed_rows_round_trip_bit_for_bit_and_the_size_is_as_documented():
    rows = (row(1, 9.8, role=G), row(3, 9.6, ball=None, role=None), row(4, 9.9, role=P))
    m = relaying(rows=rows)
    data = encode(m)
    assert len(data) == SIZE + 1 + 3 * ROW_SIZE == 229
    assert data[6] & FLAG_RELAYED and data[SIZE - 4] == 3
    back = decode(data, expected_team="blue")
    assert back == m and back.relay_dropped == 0
    assert back.relayed == rows  # Every field, send time (float64) included: the same row as heard directly.
    assert len(encode(dataclasses.replace(m, relayed=()))) == SIZE == 63  # No rows: the plain 63 bytes.


def test_the_largest_message_fits_a_576_byte_datagram():
    rows = tuple(row(p, 9.0 + 0.01 * p) for p in range(3, 3 + MAX_RELAYED))
    assert len(encode(relaying(rows=rows))) <= 576 - 60 - 8
    with pytest.raises(ValueError, match="relayed"):
        relaying(rows=rows + (row(30, 9.0),))


@pytest.mark.parametrize("bad, match", [
    (lambda: row(2, 9.0), "relaying sender"),
    (lambda: row(3, 10.5), "after its relaying"),
    (lambda: row(3, 9.0, team="red"), "team"),
    (lambda: relaying(sender=3, t=9.0, rows=(row(4, 8.0),)), "of its own"),
])
def test_a_row_that_cannot_be_relayed_is_refused(bad, match):
    with pytest.raises(ValueError, match=match):
        relaying(rows=(bad(),))
    with pytest.raises(ValueError, match="twice"):
        relaying(rows=(row(3, 9.0), row(3, 9.2)))


def _with_row_bytes(rows_bytes):
    """A relaying message whose relay block holds exactly these row bytes, with a good outer CRC."""
    body = encode(relaying(rows=(row(3, 9.0),)))[:SIZE - 4]
    return _recrc(body + bytes([len(rows_bytes)]) + b"".join(rows_bytes))


def test_malformed_relayed_rows_are_dropped_and_counted_the_rest_kept():
    good = encode(relaying(rows=(row(3, 9.0), row(4, 9.1))))
    first, second = good[ROW0:ROW0 + ROW_SIZE], good[ROW0 + ROW_SIZE:ROW0 + 2 * ROW_SIZE]
    bad_role = bytearray(first)
    bad_role[1] = 99  # No such role.
    bad_flags = bytearray(first)
    bad_flags[2] = 0x80
    own = bytearray(first)
    own[0] = 2  # The relaying sender's own number.
    later = bytearray(first)
    struct.pack_into("<d", later, 7, 11.0)  # Sent after the relaying message (10.0).
    nan_pose = bytearray(first)
    struct.pack_into("<f", nan_pose, 15, math.nan)
    for bad in (bad_role, bad_flags, own, later, nan_pose):
        m = decode(_with_row_bytes([bytes(bad), second]), expected_team="blue")
        assert [r.sender for r in m.relayed] == [4] and m.relay_dropped == 1
        assert m.pose == (0.5, -0.25, 0.75)  # The sender's own row stands.
    twice = decode(_with_row_bytes([first, first]))
    assert [r.sender for r in twice.relayed] == [3] and twice.relay_dropped == 1


def test_a_damaged_or_ill_sized_relay_block_makes_the_whole_copy_corrupt():
    data = encode(relaying(rows=(row(3, 9.0), row(4, 9.1))))
    for k in range(len(data)):  # Every single byte error in flight is caught by the outer CRC.
        damaged = bytearray(data)
        damaged[k] ^= 0x41
        with pytest.raises(MessageError):
            decode(bytes(damaged))
    with pytest.raises(TruncatedMessageError):
        decode(data[:-1])
    with pytest.raises(CorruptMessageError):
        decode(_recrc(data[:-4] + b"\x00"))  # One byte more than its count says.
    body = bytearray(data[:ROW0])
    body[ROW0 - 1] = 0  # The relay flag with no rows.
    with pytest.raises(CorruptMessageError, match="row count"):
        decode(_recrc(bytes(body)))


@settings(max_examples=150, deadline=None)
@given(edits=st.lists(st.tuples(st.integers(0, 228), st.integers(0, 255)), max_size=6), keep_crc=st.booleans())
def test_fuzzed_relaying_messages_never_raise_anything_but_message_error(edits, keep_crc):
    data = bytearray(encode(relaying(rows=(row(1, 9.8, role=G), row(3, 9.6), row(4, 9.9)))))
    for k, v in edits:
        data[k] = v
    if keep_crc:
        data = bytearray(_recrc(bytes(data[:-4])))
    try:
        m = decode(bytes(data), expected_team="blue")
    except MessageError:
        return
    assert len(m.relayed) + m.relay_dropped == data[SIZE - 4]


# --- the radio ------------------------------------------------------------------------------------

def test_the_radio_counts_relayed_rows_and_drops_malformed_ones():
    r = Radio(RadioConfig(latency_s=0.0, jitter_s=0.0), np.random.default_rng(0))
    for p in (2, 3):
        r.join("blue", p)
    assert "relayed" not in r.counters("blue").as_dict()  # No relaying: the summary as before.
    good = encode(relaying(rows=(row(3, 9.0), row(4, 9.1))))
    bad = bytearray(good[ROW0:ROW0 + ROW_SIZE])
    bad[1] = 99
    r.inject(good, "blue", 3, 0.0)
    r.inject(_with_row_bytes([bytes(bad), good[ROW0 + ROW_SIZE:ROW0 + 2 * ROW_SIZE]]), "blue", 3, 0.0)
    out = r.receive("blue", 3, now=0.0)
    c = r.counters("blue")
    assert len(out) == c.delivered == 2
    assert (c.relayed, c.dropped_relayed) == (3, 1)
    assert c.as_dict()["dropped_relayed"] == 1


# --- the world model ------------------------------------------------------------------------------

def test_a_relayed_row_older_than_the_held_direct_row_is_ignored():
    wm = WorldModel("blue", 3, RELAY)
    assert wm.ingest(row(4, 10.0, pose=(1.0, 0.0, 0.0)), now=10.2)
    taken = wm.ingest(relaying(2, 10.3, rows=(row(4, 9.8, pose=(9.0, 0.0, 0.0)),)), now=10.5)
    assert taken  # 2's own row is new...
    assert wm.teammates(10.5)[4].pose == (1.0, 0.0, 0.0)  # ...4's relayed one is older than the held one.
    # The same row relayed again (equal send time and sequence) is no news either.
    wm.ingest(relaying(2, 10.5, rows=(row(4, 10.0, pose=(1.0, 0.0, 0.0)),)), now=10.7)
    assert wm.teammates(10.7)[4].send_time == 10.0


def test_a_relayed_row_keeps_the_teammate_a_robot_is_deaf_to():
    cfg = CoordinationConfig(relay_rows=True, teammate_timeout=1.5)
    deaf = WorldModel("blue", 3, cfg)
    plain = WorldModel("blue", 3, cfg.replace(relay_rows=False))
    for wm in (deaf, plain):
        wm.update_own(0.0, (0.0, 0.0, 0.0), ball=(0.2, 0.0))
        wm.ingest(row(4, 0.0, role=S), now=0.2)  # 4 heard once, then its link to 3 goes into a burst.
    for k in range(1, 20):  # 2 hears 4 throughout and relays its rows.
        t = 0.2 * k
        for wm in (deaf, plain):
            wm.ingest(relaying(2, t, rows=(row(4, t - 0.3, pose=(0.1 * k, 0.0, 0.0), role=S),)), now=t + 0.2)
    now = 0.2 * 19 + 0.2
    assert 4 in deaf.teammates(now) and 4 not in plain.teammates(now)
    assert deaf.teammates(now)[4].pose == pytest.approx((1.9, 0.0, 0.0))
    assert plain.teammates(now)[2].relayed == ()  # Kept rows carry no relay block of their own.


def test_relaying_does_not_keep_a_silent_robot_past_the_timeout():
    cfg = CoordinationConfig(relay_rows=True)
    wm = WorldModel("blue", 3, cfg)
    last = row(4, 5.0)  # 4's last message before it died; 3 missed it, 2 heard it.
    for k in range(30):  # 2 relays that last row for 6 s.
        t = 5.2 + 0.2 * k
        wm.ingest(relaying(2, t, rows=(last,)), now=t + 0.15)
        assert (4 in wm.teammates(t + 0.15)) == (t + 0.15 - 5.0 <= cfg.teammate_timeout)


def test_relayed_rows_are_ignored_without_the_option():
    wm = WorldModel("blue", 3)
    assert wm.ingest(relaying(2, 1.0, rows=(row(4, 0.9),)), now=1.1)
    assert sorted(wm.teammates(1.1)) == [2]


def test_a_relayed_striker_claim_makes_a_deaf_robot_defer():
    """3 and 4 both took the striker role and do not hear each other; 2 hears both and relays.
    3's claim is the older one: 4 learns of it by relay and defers."""
    cfg = CoordinationConfig(relay_rows=True, confirm_s=0.0)
    wm = WorldModel("blue", 4, cfg)
    wm.update_own(1.0, (0.3, 0.0, 0.0), ball=(0.5, 0.0))
    wm.role = S
    wm.make_message(1.0)  # 4 claims striker from 1.0.
    for k in range(4):
        t = 1.2 + 0.2 * k
        wm.update_own(t, (0.3, 0.0, 0.0), ball=(0.5, 0.0))
        # 3 claims from 0.8 (before 4) and keeps claiming: it has not heard 4.
        wm.ingest(relaying(2, t, rows=(row(3, t - 0.1, pose=(0.2, 0.1, 0.0), ball=(0.5, 0.0), role=S),)),
                  now=t + 0.15)
        if k == 0:
            wm._heard[3].claim_since = 0.8
        wm.make_message(t + 0.15)
        wm.decide(t + 0.15)
    assert wm.role is not S and wm.last_assignment[3] is S


# --- agreement and determinism --------------------------------------------------------------------

coord = st.floats(-2.6, 2.6, allow_nan=False)
robot = st.fixed_dictionaries({
    "pose": st.tuples(coord, st.floats(-1.7, 1.7), st.floats(-math.pi, math.pi)),
    "ball": st.one_of(st.none(), st.tuples(coord, st.floats(-1.7, 1.7))),
    "age": st.floats(0.0, 3.0),
    "role": st.sampled_from([None, S, D, P]),
})


@settings(max_examples=150, deadline=None)
@given(robots=st.lists(robot, min_size=3, max_size=5), deaf=st.data())
def test_robots_holding_rows_by_relay_agree_with_those_that_heard_them(robots, deaf):
    """Every robot hears every other directly, except that each link listed in `cut` is lost; the
    rows it misses come relayed by a robot that heard them. All hold the same rows: all agree."""
    n = len(robots)
    models = []
    for p, r in enumerate(robots, start=1):
        wm = WorldModel("blue", p, RELAY)
        wm.role = G if p == 1 else r["role"]
        wm.update_own(1.0, r["pose"], r["ball"], ball_age=r["age"] if r["ball"] is not None else 0.0)
        models.append(wm)
    first = {wm.player: decode(encode(wm.make_message(1.0))) for wm in models}
    # Robot n hears everyone directly; the others miss some senders (but never robot n).
    cut = deaf.draw(st.sets(st.tuples(st.integers(1, n - 1), st.integers(1, n - 1)).filter(lambda l: l[0] != l[1])))
    for wm in models:
        for q, m in first.items():
            if (q, wm.player) not in cut:
                wm.ingest(m, 1.1)
    relay = decode(encode(models[-1].make_message(1.15)))  # Robot n relays everyone's first rows.
    for wm in models[:-1]:
        wm.ingest(relay, 1.3)
    allocations = []
    for wm in models:
        assert sorted(wm.teammates(1.3)) == [q for q in range(1, n + 1) if q != wm.player]
        wm.decide(1.3)
        allocations.append(wm.last_assignment)
    # Robot n's own row is newer in its own model (it sent again at 1.15); the others hold that
    # newer row too, from the relaying message itself: so all hold the same rows.
    assert all(a == allocations[0] for a in allocations), allocations


class Team:
    """Four robots that all see the ball, talking over a bursty radio (as `bench roles`' burst40)."""

    POSES = {1: (-2.5, 0.0, 0.0), 2: (-1.0, 0.5, 0.0), 3: (0.0, 0.5, math.pi), 4: (1.0, -1.0, 0.0)}

    def __init__(self, cfg, seed, radio=RadioConfig(loss=0.4, burst_length=8.0, latency_s=0.15, jitter_s=0.1)):
        self.radio = Radio(radio, np.random.default_rng(seed))
        self.models = {p: WorldModel("blue", p, cfg, send_phase=0.05 * (p - 1)) for p in self.POSES}
        for p in self.POSES:
            self.radio.join("blue", p)

    def run(self, seconds, ball=(-0.4, 0.2)):
        """Ticks of 0.05 s; per tick every robot's (role, rows held); and the share of (tick, robot,
        teammate) after the first 2 s where the robot holds no row of the teammate younger than 1 s."""
        out, stale, counted = [], 0, 0
        for k in range(int(seconds / 0.05)):
            t = 0.05 * k
            for p, wm in self.models.items():
                for m in self.radio.receive("blue", p, t):
                    wm.ingest(m, t)
                wm.update_own(t, self.POSES[p], ball=ball)
                if wm.broadcast_due(t):
                    self.radio.send(wm.make_message(t), t)
                    wm.decide(t)
                held = wm.teammates(t)
                if t > 2.0:
                    ages = [t - held[q].send_time if q in held else math.inf for q in self.POSES if q != p]
                    stale += sum(a > 1.0 for a in ages)
                    counted += len(ages)
                out.append((p, wm.role, tuple(sorted((q, m.send_time) for q, m in held.items()))))
        return out, stale / counted


def test_relay_keeps_rows_younger_under_bursts_and_plays_the_same_twice():
    base = CoordinationConfig(teammate_timeout=1.5)
    plain, plain_stale = Team(base, seed=3).run(40.0)
    relay, relay_stale = Team(base.replace(relay_rows=True), seed=3).run(40.0)
    again, _ = Team(base.replace(relay_rows=True), seed=3).run(40.0)
    assert relay == again  # Deterministic: the same seed, the same rounds.
    # Bursts of 8 at 5 Hz last 1.6 s on average: without relay rows are often over 1 s old.
    assert plain_stale > 0.05
    assert relay_stale < plain_stale / 2, (plain_stale, relay_stale)


def test_with_no_loss_relaying_changes_nothing():
    """Without loss a direct copy (10-15 ms) always beats a relayed one (two hops of at least 10 ms):
    no relayed row is ever newer than the one held, so the team plays as without the option."""
    base = CoordinationConfig()
    plain, _ = Team(base, seed=5, radio=RadioConfig()).run(10.0)
    relay, _ = Team(base.replace(relay_rows=True), seed=5, radio=RadioConfig()).run(10.0)
    assert relay == plain
