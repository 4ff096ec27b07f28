"""The radio: teammates only, latency and jitter, measured loss and bursts, bad copies counted not raised."""

import math
import struct
import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coordination.config import RadioConfig
from coordination.messages import VERSION, CoordinationMessage, encode
from coordination.radio import Radio
from coordination.roles import Role


def msg(sender=2, seq=0, t=0.0, team="blue"):
    return CoordinationMessage(team=team, sender=sender, seq=seq, send_time=t, pose=(0.0, 0.0, 0.0),
                               ball=(1.0, 0.0), ball_age=0.0, ball_confidence=1.0, ball_distance=1.0,
                               role=Role.STRIKER)


def radio(seed=0, players=(1, 2, 3, 4), teams=("blue", "red"), **cfg):
    r = Radio(RadioConfig(**cfg), np.random.default_rng(seed))
    for team in teams:
        for p in players:
            r.join(team, p)
    return r


def test_only_teammates_hear_after_the_latency():
    r = radio(latency_s=0.05, jitter_s=0.0)
    r.send(msg(sender=2), now=1.0)
    assert r.receive("blue", 3, now=1.04) == []
    assert [m.sender for m in r.receive("blue", 3, now=1.05)] == [2]
    assert r.receive("blue", 3, now=2.0) == []  # Each copy is delivered once.
    assert r.receive("blue", 2, now=2.0) == []  # Not the sender.
    assert all(r.receive("red", p, now=2.0) == [] for p in (1, 2, 3, 4))  # Not the other team.
    c = r.counters("blue")
    assert (c.sent, c.copies, c.delivered, c.lost) == (1, 3, 1, 0)
    assert r.counters("red").sent == 0
    assert r.in_flight() == 2  # Players 1's and 4's copies are still waiting.


def test_jitter_bounds_the_delay_and_may_reorder():
    r = radio(players=(2, 3), teams=("blue",), latency_s=0.02, jitter_s=0.1)
    arrivals = []
    for k in range(200):
        r.send(msg(sender=2, seq=k, t=k * 0.01), now=k * 0.01)
    t = 0.0
    while t < 3.0:
        for m in r.receive("blue", 3, now=t):
            delay = t - m.send_time
            assert 0.02 - 1e-9 <= delay <= 0.02 + 0.1 + 0.001 + 1e-9
            arrivals.append(m.seq)
        t += 0.001
    assert sorted(arrivals) == list(range(200))
    assert arrivals != sorted(arrivals)  # 0.1 s of jitter on 10 ms spacing reorders some.


def _loss_pattern(seed, n, **cfg):
    """Which of n messages from 2 reached 3 (True = lost)."""
    r = radio(seed=seed, players=(2, 3), teams=("blue",), latency_s=0.0, jitter_s=0.0, **cfg)
    got = set()
    for k in range(n):
        r.send(msg(sender=2, seq=k, t=k * 0.2), now=k * 0.2)
        got.update(m.seq for m in r.receive("blue", 3, now=k * 0.2))
    return [k not in got for k in range(n)], r.counters("blue")


def _mean_run(lost):
    runs, n = [], 0
    for x in lost + [False]:
        if x:
            n += 1
        elif n:
            runs.append(n)
            n = 0
    return sum(runs) / len(runs)


def test_measured_independent_loss_matches_the_configured_rate():
    r = radio(seed=1, latency_s=0.0, jitter_s=0.0, loss=0.3)
    for k in range(5000):
        r.send(msg(sender=1 + k % 4, seq=k, t=k * 0.05), now=k * 0.05)
    c = r.counters("blue")
    assert c.copies == 15000
    assert c.lost + sum(len(r.receive("blue", p, now=1e9)) for p in (1, 2, 3, 4)) == c.copies
    assert c.loss_rate == pytest.approx(0.3, abs=4 * math.sqrt(0.21 / 15000))
    lost, _ = _loss_pattern(2, 20000, loss=0.3)
    assert _mean_run(lost) == pytest.approx(1 / 0.7, rel=0.05)  # Independent losses: geometric runs.


def test_measured_burst_loss_matches_rate_and_burst_length():
    lost, c = _loss_pattern(3, 20000, loss=0.2, burst_length=4.0)
    assert c.loss_rate == pytest.approx(0.2, abs=0.03)
    assert sum(lost) / len(lost) == pytest.approx(c.loss_rate)
    assert _mean_run(lost) == pytest.approx(4.0, rel=0.1)


def test_no_loss_and_total_loss():
    assert _loss_pattern(0, 100, loss=0.0)[1].lost == 0
    assert _loss_pattern(0, 100, loss=1.0)[1].lost == 100
    assert _loss_pattern(0, 100, loss=1.0, burst_length=5.0)[1].lost == 100


def test_same_seed_same_deliveries():
    def run(seed):
        r = radio(seed=seed, loss=0.3, burst_length=2.0, latency_s=0.01, jitter_s=0.05)
        out = []
        for k in range(300):
            r.send(msg(sender=1 + k % 4, seq=k, t=k * 0.05), now=k * 0.05)
            for p in (1, 2, 3, 4):
                out.extend((p, m.sender, m.seq) for m in r.receive("blue", p, now=k * 0.05))
        return out
    assert run(7) == run(7)
    assert run(7) != run(8)


def test_bad_copies_are_dropped_and_counted():
    r = radio(latency_s=0.0, jitter_s=0.0)
    good = encode(msg(sender=2))
    wrong_version = bytearray(good)
    wrong_version[2] = VERSION + 1
    wrong_version = bytes(wrong_version[:-4]) + struct.pack("<I", zlib.crc32(bytes(wrong_version[:-4])))
    r.inject(good[:20], "blue", 3, 0.0)
    r.inject(b"\xff" * 54, "blue", 3, 0.0)
    r.inject(encode(msg(sender=2, team="red")), "blue", 3, 0.0)
    r.inject(wrong_version, "blue", 3, 0.0)
    r.inject(good, "blue", 3, 0.0)
    out = r.receive("blue", 3, now=0.0)
    assert [m.sender for m in out] == [2]
    c = r.counters("blue")
    assert (c.dropped_corrupt, c.dropped_foreign, c.dropped_version, c.delivered) == (2, 1, 1, 1)
    assert r.counters().dropped_corrupt == 2
    assert set(c.as_dict()) >= {"sent", "lost", "delivered", "dropped_corrupt", "dropped_foreign",
                                "dropped_version"}


def test_corruption_in_flight_is_caught():
    r = radio(seed=5, players=(2, 3), teams=("blue",), latency_s=0.0, jitter_s=0.0, corruption=0.5)
    got = 0
    for k in range(400):
        r.send(msg(sender=2, seq=k, t=k * 0.2), now=k * 0.2)
        got += len(r.receive("blue", 3, now=k * 0.2))
    c = r.counters("blue")
    assert 150 < c.corrupted < 250
    assert c.dropped_corrupt == c.corrupted  # A one-byte flip never gets past the checksum.
    assert got == c.delivered == 400 - c.corrupted


@settings(max_examples=200, deadline=None)
@given(payloads=st.lists(st.binary(max_size=70), max_size=10))
def test_fuzzed_copies_never_break_the_receiver(payloads):
    r = radio(latency_s=0.0, jitter_s=0.0)
    for p in payloads:
        r.inject(p, "blue", 3, 0.0)
        r.send_bytes(p, "blue", 2, 0.0)
    out = r.receive("blue", 3, now=1.0)
    c = r.counters("blue")
    assert len(out) == c.delivered
    assert c.delivered + c.dropped_corrupt + c.dropped_foreign + c.dropped_version == 2 * len(payloads)


def test_needs_an_explicit_generator():
    with pytest.raises(ValueError, match="Generator"):
        Radio(RadioConfig(), rng=42)  # type: ignore[arg-type]


def test_join_validates_team_and_player():
    r = radio()
    with pytest.raises(ValueError, match="green"):
        r.join("green", 2)
    with pytest.raises(ValueError, match="player number"):
        r.join("blue", 0)
