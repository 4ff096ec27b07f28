"""The ball's touches counted at every physics step (issue 13's first-touch trace).

A tick's look (`switchsim.contacts.Contacts.now`) sees the contacts of one
instant a brain period, so a hit shorter than a period was mostly missed. The
ball's contact sensors (`arena.composer.add_ball_touch_sensors`), read from
every step of the period (`switchsim.contacts.BallTouches`), see each step.
"""

import mujoco
import numpy as np

from arena import composer
from switchsim import config, match
from switchsim.contacts import BallTouches, Contacts


def _cfg(**m):
    return config.Config().replace(match={"minutes": 0.1, "perception": "global", "seed": 2, **m})


def test_sensors_agree_with_the_contact_list_at_every_step():
    """The ball dropped on a robot: at every step each sensor's robots are the contact list's."""
    world = composer.compose(2, 1)
    model, data = world.model, mujoco.MjData(world.model)
    world.reset_to_kickoff(data)
    mujoco.mj_forward(model, data)
    robots = [world.indices[s] for s in world.robots]
    contacts = Contacts(model, robots)
    x, y = data.xpos[robots[1].trunk_body_id, :2]
    world.place_ball(data, float(x), float(y))
    data.qpos[world.ball_qpos + 2] = 0.4  # Above the trunk: it falls on the robot and bounces.
    touching = 0
    for _ in range(400):
        mujoco.mj_step(model, data)  # `data.contact` and the sensors both come from the step's start.
        sensed = set(np.flatnonzero(data.sensordata[world.ball_touch_sensors] > 0).tolist())
        assert sensed == contacts.now(data)[1]
        touching += bool(sensed)
    assert touching > 10


def test_period_touches_hold_single_step_hits_and_times():
    touches = BallTouches([2, 0], dt=0.002)
    rows = np.zeros((16, 3))
    rows[5, 2] = 1.0  # Robot 0 touches at one step only.
    rows[9:12, 0] = 2.0  # Robot 1 for three steps.
    touches.record(1.0, rows)
    assert touches.robots() == {0, 1}
    assert touches.first(since=0.0) == 1.0 + 5 * 0.002
    assert touches.first(since=1.011) == 1.0 + 9 * 0.002
    assert touches.first(since=1.03) is None
    assert touches.seconds(np.array([True, False])) == 0.002
    assert abs(touches.seconds(np.array([True, True])) - 4 * 0.002) < 1e-12


def test_look_sees_the_last_step_of_the_period_and_the_period_holds_more():
    """In a match the tick's look is the period's last row, and the rows find touches the look missed."""
    m = match.Match(_cfg(minutes=0.5))
    missed = 0
    for _ in range(int(round(20.0 / m.tick_dt))):
        m.tick()
        rows = m.pitch.touches.steps
        assert rows.shape == (m.config.match.motion_frames * m.config.control_every, len(m.robots))
        m.pitch.look()
        assert set(np.flatnonzero(rows[-1]).tolist()) == m.pitch.contacts[1]
        missed += bool(m.pitch.touches.robots() - m.pitch.contacts[1])
    assert m.summary()["time_to_first_touch_s"]
    assert missed > 0  # Periods with a touch the one-instant look did not see.
    m.close()


def test_held_path_records_the_same_touches_as_the_rollout():
    fast, held = match.Match(_cfg()), match.Match(_cfg())
    held.stepper.step_by_step = True  # Tick by tick from the live data, as with a scenario's hold.
    a, b = [], []
    for _ in range(int(round(6.0 / fast.tick_dt))):
        fast.tick()
        held.tick()
        a.append(fast.pitch.touches.steps.copy())
        b.append(held.pitch.touches.steps.copy())
    np.testing.assert_array_equal(np.array(a), np.array(b))
    assert np.array(a).any()
    for m in (fast, held):
        m.close()


def test_a_touch_before_the_restart_is_not_its_first_touch():
    """The stats count a first touch only at or after the placement that restarted play."""
    m = match.Match(_cfg())
    stats = m.stats
    stats.on_kickoff(2.0)
    n = len(m.robots)
    touches = BallTouches(list(range(n)), dt=0.002)
    rows = np.zeros((16, n))
    rows[:3, 1] = 1.0  # Steps at 1.968-1.972 s: before the placement.
    touches.record(1.968, rows)
    stats.on_tick(m.data, 2.0, m.actions, [False] * n, (set(), {1}), touches)
    assert stats.first_touch == [] and stats._kickoff_t == 2.0
    rows[:] = 0.0
    rows[7, 1] = 1.0
    touches.record(2.0, rows)
    stats.on_tick(m.data, 2.032, m.actions, [False] * n, (set(), set()), touches)
    assert stats.first_touch == [0.014]
    m.close()


def test_bench_field_sim_counts_every_step_of_a_control_tick():
    """`bench kick`'s robot (`FieldSim.touching_ball`): a tick touched the ball if any of its physics
    steps did, by the contact list of each step (played on a twin stepped by hand)."""
    from switchsim.bench.field_sim import FieldSim
    sims = FieldSim(), FieldSim()
    for sim in sims:
        x, y, heading = sim.pose
        sim.reset((x, y, heading), (x + 0.3, y))
        sim.world.place_ball(sim.data, x, y)
        sim.data.qpos[sim.world.ball_qpos + 2] = 0.4  # Falls on the trunk and bounces off.
    sim, twin = sims
    contacts = Contacts(twin.model, [twin.index])
    got, want = [], []
    for _ in range(100):
        targets = sim.walk.stand_targets()
        sim.play(targets)
        got.append(sim.touching_ball())
        twin.data.ctrl[twin.index.ctrl] = targets
        seen = False
        for _ in range(twin.substeps):
            mujoco.mj_step(twin.model, twin.data)
            seen = seen or bool(contacts.now(twin.data)[1])
        want.append(seen)
    assert got == want
    assert any(got) and not all(got)
