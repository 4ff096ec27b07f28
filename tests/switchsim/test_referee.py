"""The referee: out balls come back per the rule, penalties are detected and (league rules) applied."""

import numpy as np

from arena.dimensions import BALL_RADIUS, DEFAULT_FIELD
from switchsim.referee import BallStuck, Goal, Penalty, Referee
from switchsim import config, decisions, match, referee


def test_out_restart_position_follows_the_rule():
    d = DEFAULT_FIELD
    # Over the left side line near the centre, last touched by blue: 0.5 m inside, 1 m toward blue's goal (-x).
    assert referee.out_restart_position(np.array([0.2, 1.9, 0.04]), "blue", d) == (0.2 - 1.0, d.half_width - 0.5)
    # Last touched by red: 1 m toward red's goal (+x).
    assert referee.out_restart_position(np.array([0.2, -1.9, 0.04]), "red", d) == (1.2, -(d.half_width - 0.5))
    # Over an end line beside the goal: clamped inside the field.
    x, y = referee.out_restart_position(np.array([2.8, 1.0, 0.04]), "blue", d)
    assert x == d.half_length - 0.5 - 1.0 and y == 1.0


def test_ball_out_is_put_back_in_a_match():
    m = match.Match(config.Config().replace(match={"minutes": 1, "perception": "global"}))
    m.place_ball(1.0, 1.85)
    m.data.qvel[m.world.ball_qvel + 1] = 1.0  # Roll it over the side line.
    m.play(1.5)
    outs = m.events.of_type("ball_out")
    assert outs and outs[0]["line"] == "side"
    x, y = outs[0]["restart"]
    assert abs(y) == DEFAULT_FIELD.half_width - 0.5


def test_illegal_defender_counted_under_paper_rules_applied_under_league():
    for rules, applied in (("paper", False), ("league", True)):
        m = match.Match(config.Config().replace(match={"minutes": 1, "perception": "global", "rules": rules}))
        i = m.names.index("blue/3")
        m.place_robot(i, -2.4, 0.3, 0.0)  # Inside its own penalty area.
        m.play(0.1)
        calls = [e for e in m.events.of_type("penalty") if e["robot"] == "blue/3"]
        assert calls and calls[0]["offence"] == "illegal_defender" and calls[0]["applied"] is applied
        off = bool(abs(m.data.xpos[m.robots[i].trunk_body_id, 1]) > DEFAULT_FIELD.carpet_width / 2)
        assert off is applied


def test_penalised_robot_leaves_and_comes_back():
    m = match.Match(config.Config().replace(match={"minutes": 1, "perception": "global", "rules": "league"}))
    i = m.names.index("blue/4")
    m.referee.penalise(m.pitch, i, m.data.time, 2.0)  # Off the field until t = 2 s.
    assert m.data.qpos[m.robots[i].root_qpos + 1] > DEFAULT_FIELD.carpet_width / 2
    m.play(1.0)
    assert m.referee.is_penalised(i, m.data.time)
    m.play(1.5)
    assert m.events.of_type("unpenalise")
    x, y = m.data.xpos[m.robots[i].trunk_body_id, :2]
    assert abs(y) < DEFAULT_FIELD.half_width and abs(x) < 0.5  # Back at the halfway line.


def test_same_seed_same_summary():
    cfg = config.Config().replace(match={"minutes": 0.1, "perception": "global", "seed": 5})
    a, b = match.run(cfg), match.run(cfg)
    for s in (a, b):
        for key in ("wall_time_s", "real_time_factor"):
            s.pop(key)
    assert a == b


def test_a_ball_at_rest_for_too_long_is_put_back_into_play():
    ref = Referee(DEFAULT_FIELD, [("blue", 1), ("blue", 2)], "paper", stuck_ball_s=20.0)
    ball = np.array([-2.74, -1.54, BALL_RADIUS])  # On the goal line by the corner, out of reach.
    xy = np.array([[-2.4, 0.0], [-2.9, -1.3]])
    still = np.zeros((2, 2))
    calls = []
    for k in range(0, 700):  # 22.4 s in 32 ms steps.
        calls += ref.observe(k * 0.032, ball, xy, still, [False, False], set(), set())
    stuck = [d for d in calls if isinstance(d, BallStuck)]
    assert len(stuck) == 1 and ref.counts["ball_stuck"] == 1
    x, y = stuck[0].restart
    assert abs(x) <= DEFAULT_FIELD.half_length - 0.5 + 1e-9 and abs(y) <= DEFAULT_FIELD.half_width - 0.5 + 1e-9
    # A ball that keeps moving, or a referee told not to, never calls it.
    off = Referee(DEFAULT_FIELD, [("blue", 1)], "paper", stuck_ball_s=0.0)
    assert not [d for k in range(700) for d in off.observe(k * 0.032, ball, xy[:1], still[:1], [False], set(),
                                                            set()) if isinstance(d, BallStuck)]


def test_decisions_are_typed_and_name_robots_only_in_their_events():
    ref = Referee(DEFAULT_FIELD, [("blue", 1), ("blue", 2)], "league")
    names = ref.names
    assert Goal("blue", 1).fields(names) == {"team": "blue", "scorer": "blue/2"}
    assert Goal("red", None).fields(names)["scorer"] is None
    push = Penalty(0, "pushing", True, 30.0, pushed=1, teammates=True)
    assert push.kind == "penalty" and push.fields(names) == {
        "robot": "blue/1", "offence": "pushing", "applied": True, "duration": 30.0, "pushed": "blue/2",
        "teammates": True}
    assert not hasattr(referee, "StandUp") and not hasattr(decisions, "StandUp")  # No stand-up in live play.


def test_the_referee_applies_its_own_goal():
    """A goal under paper rules: scored, logged, the ball back on the centre spot, robots where they are."""
    m = match.Match(config.Config().replace(match={"minutes": 1, "perception": "global"}))
    m.place_ball(1.0, 1.0)
    robot = m.data.xpos[m.robots[1].trunk_body_id].copy()
    m.referee.apply(m.pitch, Goal("blue", 1), m.data.time)
    assert m.score == {"blue": 1, "red": 0}
    assert [e["type"] for e in m.events.events[-2:]] == ["goal", "ball_to_centre"]
    assert m.events.events[-2]["scorer"] == "blue/2"
    np.testing.assert_allclose(m.world.ball_position(m.data)[:2], (0.0, 0.0), atol=1e-9)
    np.testing.assert_array_equal(m.data.xpos[m.robots[1].trunk_body_id], robot)
    m.close()


def test_ball_holding_is_called_after_three_seconds_of_contact_per_rule_set():
    from switchsim.decisions import BallHolding
    xy = np.array([[0.0, 0.0], [1.0, 1.0]])
    still = np.zeros((2, 2))
    ball = np.array([0.17, 0.0, BALL_RADIUS])
    for rules, applied in (("paper", False), ("league", True)):
        ref = Referee(DEFAULT_FIELD, [("blue", 2), ("blue", 3)], rules)
        calls = []
        for k in range(0, 110):  # 3.52 s of contact by robot 0.
            calls += ref.observe(k * 0.032, ball, xy, still, [False, False], set(), {0})
        held = [d for d in calls if isinstance(d, BallHolding)]
        assert len(held) == 1 and held[0].robot == 0 and held[0].applied is applied
        assert held[0].held_s > referee.BALL_HOLDING_TIME and held[0].fields(["a", "b"])["offence"] == "ball_holding"
        assert ref.counts["ball_holding"] == 1
        assert ref.is_penalised(0, 3.6) is applied
    # A grab that lets go for longer than the contact gap before 3 s is never called.
    ref = Referee(DEFAULT_FIELD, [("blue", 2), ("blue", 3)], "league")
    calls = []
    for k in range(0, 200):
        touching = {0} if (k * 0.032) % 3.0 < 2.8 else set()
        calls += ref.observe(k * 0.032, ball, xy, still, [False, False], set(), touching)
    assert not [d for d in calls if isinstance(d, BallHolding)]


def test_a_robot_still_down_after_the_leagues_time_is_penalised_under_both_rule_sets():
    """Down for over FALLEN_ROBOT_TIME: a `fallen_robot` penalty, applied under paper rules too, counted on its
    own; a robot that gets up in time is not called."""
    for rules in ("paper", "league"):
        ref = Referee(DEFAULT_FIELD, [("blue", 1), ("blue", 2)], rules)
        ball = np.array([1.0, 1.0, BALL_RADIUS])
        xy = np.array([[-2.4, 0.0], [0.0, 0.5]])
        still = np.zeros((2, 2))
        calls = []
        for k in range(int(12.0 / 0.032)):
            t = k * 0.032
            up_again = t > 5.0  # blue/1 gets up after 5 s; blue/2 stays down.
            calls += ref.observe(t, ball, xy, still, [not up_again, True], set(), set())
        fallen = [d for d in calls if isinstance(d, Penalty) and d.offence == "fallen_robot"]
        assert [d.robot for d in fallen] == [1], rules
        assert fallen[0].applied and fallen[0].duration == referee.PENALTY_DURATION
        assert ref.counts["fallen_robot"] == 1 and ref.is_penalised(1, 12.0)
        assert not ref.is_penalised(0, 12.0)


def test_a_fallen_robot_in_a_match_is_taken_off_not_stood_up():
    """A robot held down: after the league's time it leaves the field as a penalty (the referee has no stand-up)."""
    m = match.Match(config.Config().replace(match={"minutes": 1, "perception": "global", "rules": "paper"}))
    i = m.names.index("blue/4")
    m.pitch.fallen[i] = True
    referee_fallen = m.referee.observe
    m.referee.observe = lambda t, ball, xy, vel, fallen, rc, bc, drive=None: referee_fallen(
        t, ball, xy, vel, [f or k == i for k, f in enumerate(fallen)], rc, bc, drive)  # As if it never got up.
    m.play(referee.FALLEN_ROBOT_TIME + 0.5)
    calls = [e for e in m.events.of_type("penalty") if e["offence"] == "fallen_robot"]
    assert [e["robot"] for e in calls] == ["blue/4"] and calls[0]["applied"] is True
    assert m.data.qpos[m.robots[i].root_qpos + 1] > DEFAULT_FIELD.carpet_width / 2  # Off the field.
    summary = m.summary()
    assert summary["fallen_robot_penalties"] == 1


def _walk_into_a_standing_robot(blue: int, red: int, seconds: float = 5.0):
    """The first robot walks (0.3 m/s) into the side of the second, which stands; the referee watches
    the physics through the match's own contact reading. Returns the referee's decisions."""
    import mujoco

    from arena import composer
    from controllers.walk import OmniWalk, WalkCommand
    from switchsim.contacts import Contacts

    world = composer.compose(blue, red)
    m, d = world.model, mujoco.MjData(world.model)
    world.reset_to_kickoff(d)
    walker, stander = world.robots[0], world.robots[1]
    for slot in world.robots[2:]:
        world.place_robot(d, slot, (2.0, 1.5 - 0.5 * slot.index, 0.0))  # Out of the way.
    world.place_robot(d, walker, (-1.0, 0.0, 0.0))
    world.place_robot(d, stander, (-0.8, 0.0, np.pi / 2))
    mujoco.mj_forward(m, d)
    robots = [world.indices[s] for s in world.robots]
    contacts = Contacts(m, robots)
    ref = Referee(DEFAULT_FIELD, [(s.team, s.player) for s in world.robots], "league")
    walk = OmniWalk(control_dt=0.008)
    calls = []
    for tick in range(int(seconds / 0.008)):
        d.ctrl[robots[0].ctrl] = walk.step(WalkCommand(0.3))
        for _ in range(4):
            mujoco.mj_step(m, d)
        if tick % 4 == 0:  # The referee's period: 32 ms.
            pairs, ball = contacts.now(d)
            xy = np.array([d.xpos[r.trunk_body_id, :2] for r in robots])
            vel = np.array([d.qvel[r.root_qvel:r.root_qvel + 2] for r in robots])
            calls += ref.observe(d.time, world.ball_position(d), xy, vel, [False] * len(robots), pairs, ball,
                                 drive=contacts.drive(d))
    return calls, ref


def test_a_robot_driving_into_an_opponent_for_3_s_is_called_for_pushing_not_the_one_it_pushes():
    """Physics: the walker's steps push the standing robot back at ~2 cm/s (too slow for a closing-speed test);
    its drive is what the referee judges."""
    calls, ref = _walk_into_a_standing_robot(1, 1)
    pushes = [c for c in calls if isinstance(c, Penalty) and c.offence == "pushing"]
    assert [(c.robot, c.pushed, c.teammates) for c in pushes] == [(0, 1, False)]
    assert ref.counts["teammate_obstruction"] == 0


def test_a_teammate_driving_into_a_teammate_is_reported_as_an_obstruction_under_either_rule_set():
    calls, ref = _walk_into_a_standing_robot(2, 0)
    assert not [c for c in calls if isinstance(c, Penalty)]
    obstructions = [c for c in calls if isinstance(c, referee.Obstruction)]
    assert [(c.robot, c.blocked) for c in obstructions] == [(0, 1)] and ref.counts["teammate_obstruction"] == 1
    assert obstructions[0].fields(ref.names) == {"robot": "blue/1", "blocked": "blue/2"}


def test_contact_without_driving_is_not_pushing():
    """Two robots touching for 5 s, neither driving (no drive, no closing speed): no call."""
    ref = Referee(DEFAULT_FIELD, [("blue", 2), ("red", 2)], "league")
    xy = np.array([[0.0, 0.0], [0.2, 0.0]])
    calls = []
    for k in range(int(5.0 / 0.032)):
        calls += ref.observe(k * 0.032, np.array([2.0, 1.0, BALL_RADIUS]), xy, np.zeros((2, 2)), [False, False],
                             {(0, 1)}, set(), drive=np.array([[0.0, 0.5], [-0.3, 0.0]]))  # Weak or sideways.
    assert not calls
    # The same contact with the first robot's paws pushing it toward the second at 2 N: called after 3 s.
    ref = Referee(DEFAULT_FIELD, [("blue", 2), ("red", 2)], "paper")
    for k in range(int(5.0 / 0.032)):
        calls += ref.observe(k * 0.032, np.array([2.0, 1.0, BALL_RADIUS]), xy, np.zeros((2, 2)), [False, False],
                             {(0, 1)}, set(), drive=np.array([[2.0, 0.0], [0.0, 0.0]]))
    assert [(c.robot, c.offence, c.applied) for c in calls] == [(0, "pushing", False)]


def test_a_returning_robot_goes_along_the_halfway_line_to_a_free_spot():
    d = DEFAULT_FIELD
    rule = decisions.return_position("blue", 2, d)  # No obstacles: the rule's spot, by a side line.
    assert rule == (-0.3, d.half_width - 0.15, -np.pi / 2)
    foot = 0.166
    # A robot standing there (its geoms' discs): the returning one is moved toward the centre,
    # just far enough to touch neither it nor the ball lying beside it.
    taken = [(rule[0], rule[1], 0.115), (rule[0] + 0.07, rule[1], 0.064), (rule[0], rule[1] - 0.2, BALL_RADIUS)]
    x, y, heading = decisions.return_position("blue", 2, d, taken, foot)
    assert x == rule[0] and heading == rule[2] and 0 < y < rule[1]
    assert all(np.hypot(x - ox, y - oy) >= foot + r for ox, oy, r in taken)
    assert rule[1] - y < 0.2 + BALL_RADIUS + foot + decisions.RETURN_STEP  # The first free spot, not any.
    # That whole side of the line taken: the other side line's spot.
    side = [(rule[0], yy, 0.1) for yy in np.arange(0.0, d.half_width, 0.1)]
    assert decisions.return_position("blue", 2, d, side, foot) == (-0.3, -(d.half_width - 0.15), np.pi / 2)
    # The whole line taken: nowhere (the robot waits).
    line = side + [(rule[0], -yy, 0.1) for yy in np.arange(0.0, d.half_width, 0.1)]
    assert decisions.return_position("blue", 2, d, line, foot) is None


def test_two_robots_returning_at_once_are_not_put_down_on_each_other():
    """blue/2 and blue/4 share the rule's return spot (issue 16: a 4 v 4 half blew up, near t = 236 s,
    after blue/2 was put down on blue/4). Both come back in the same tick: they must land apart."""
    m = match.Match(config.Config().replace(match={"minutes": 1, "perception": "global", "rules": "league",
                                                   "opponents": "noswitch"}))
    a, b = m.names.index("blue/2"), m.names.index("blue/4")
    for i in (a, b):
        m.referee.penalise(m.pitch, i, m.data.time, 0.5)
    m.play(0.6)
    back = m.events.of_type("unpenalise")
    assert [e["robot"] for e in back] == ["blue/2", "blue/4"]
    trunks = m.data.xpos[[m.robots[a].trunk_body_id, m.robots[b].trunk_body_id], :2]
    assert np.hypot(*(trunks[0] - trunks[1])) > 0.3  # An ERS-7 is about 0.3 m long (scenario.ROBOT_SPACING_M).
    assert "moved_m" not in back[0] and back[1]["moved_m"] > 0  # The second is moved along the line.
    m.play(1.0)  # And the physics stays stable.
    m.close()


def test_a_penalised_robot_waits_off_the_field_through_a_kickoff():
    m = match.Match(config.Config().replace(match={"minutes": 1, "perception": "global", "rules": "league"}))
    i = m.names.index("blue/3")
    m.referee.penalise(m.pitch, i, m.data.time, 30.0)
    off = m.data.qpos[m.robots[i].root_qpos:m.robots[i].root_qpos + 2].copy()
    m.play(0.2)
    m.referee.apply(m.pitch, Goal("red", None), m.data.time)  # League rules: a kick-off.
    assert m.events.events[-1]["type"] == "kickoff"
    np.testing.assert_allclose(m.data.qpos[m.robots[i].root_qpos:m.robots[i].root_qpos + 2], off, atol=0.05)
    j = m.names.index("blue/2")  # The others are at their kick-off spots.
    np.testing.assert_allclose(m.data.xpos[m.robots[j].trunk_body_id, :2],
                               (-DEFAULT_FIELD.centre_circle_diameter / 2 - 0.25, 0.0), atol=1e-6)
    m.close()


def test_a_robot_moved_along_the_line_is_not_told_where_it_was_put():
    """The rules name the first spot only: a robot put there is told, one carried further is not."""
    m = match.Match(config.Config().replace(match={"minutes": 1, "perception": "global", "rules": "league"}))
    a, b = m.names.index("blue/2"), m.names.index("blue/4")
    rule = decisions.return_position("blue", 4, DEFAULT_FIELD)
    m.referee.penalise(m.pitch, b, m.data.time, 1.0)
    m.pitch.announced.clear()
    m.referee.apply(m.pitch, decisions.Unpenalise(b), m.data.time)  # The spot is free: put there, told.
    assert m.pitch.announced[b] == rule and "moved_m" not in m.events.events[-1]
    m.referee.penalise(m.pitch, a, m.data.time, 1.0)
    m.pitch.announced.clear()
    m.referee.apply(m.pitch, decisions.Unpenalise(a), m.data.time)  # blue/4 stands on it now.
    event = m.events.events[-1]
    assert event["type"] == "unpenalise" and event["moved_m"] > 2 * m.world.footprint_radius - 0.05
    assert a not in m.pitch.announced
    m.close()


def test_an_unresolved_return_enforced_on_a_taken_line_still_waits():
    """`Unpenalise.enforce` resolves a call that was not resolved first; when the line is taken the
    robot must wait and be tried again (it was left neither placed nor waiting)."""
    import types
    d = DEFAULT_FIELD
    ref = Referee(d, [("blue", 2)], "league")
    crowd = [(-0.3, y, 0.2) for y in np.arange(-d.half_width, d.half_width, 0.1)]
    pitch = types.SimpleNamespace(occupied=lambda i: crowd, world=types.SimpleNamespace(footprint_radius=0.166))
    decisions.Unpenalise(0).enforce(pitch, ref, 31.0)
    assert ref.is_penalised(0, 31.0 + decisions.RETURN_RETRY_S - 0.01)


def test_a_robot_waits_when_the_whole_halfway_line_is_taken_and_is_tried_again():
    import types
    d = DEFAULT_FIELD
    ref = Referee(d, [("blue", 2)], "league")
    crowd = [(x, y, 0.2) for x in (-0.3,) for y in np.arange(-d.half_width, d.half_width, 0.1)]
    pitch = types.SimpleNamespace(occupied=lambda i: crowd, world=types.SimpleNamespace(footprint_radius=0.166))
    call = decisions.Unpenalise(0).resolve(pitch, ref, 31.0)
    assert isinstance(call, decisions.ReturnDelayed) and call.fields(ref.names) == {
        "robot": "blue/2", "retry_s": decisions.RETURN_RETRY_S}
    call.enforce(pitch, ref, 31.0)
    assert ref.is_penalised(0, 31.0 + decisions.RETURN_RETRY_S - 0.01)
    xy, still = np.zeros((1, 2)), np.zeros((1, 2))
    later = ref.observe(31.0 + decisions.RETURN_RETRY_S, np.array([1.0, 1.0, BALL_RADIUS]), xy, still, [False],
                        set(), set())
    assert [type(c) for c in later] == [decisions.Unpenalise]
