"""The match's figures, accumulated tick by tick from the truth and from what the robots believe.

Kept off the hot path: one vectorised pass over the contacts a tick and a few
array operations; everything else is computed once, at the end, from counters.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from arena.dimensions import GOALKEEPER_PLAYER, Team
from coordination.roles import Role
from switchsim.contacts import BallTouches
from switchsim.hooks import Hook

JERK_SAMPLE_S = 0.1  # Seconds between the defender positions its jerk is computed from.


def robot_name(r) -> str:
    """A robot's name in events and summaries: "blue/2"."""
    return r.slot.prefix.rstrip("/")


class MatchStats(Hook):
    """Accumulates the figures of `summary.json` (docs/architecture.md, "What a run leaves behind"; issues 4 and 6).

    A hook of the match loop (`switchsim.hooks`): `before_step` once a tick, and the
    moments `on_kickoff`, `on_restart`, `on_goal`.

    Args:
      robots: the robots' handles, in the match's robot order.
      dims: the field.
      events: where role and fall events go, or None.
    """

    def __init__(self, robots, dims, events=None):
        self.robots = robots
        self.dims = dims
        n = len(robots)
        self._pos = {r.slot: i for i, r in enumerate(robots)}
        self._team = np.array([r.slot.team for r in robots])
        self.dt = 0.0
        self._last_t = None
        self.role_switches = {robot_name(r): 0 for r in robots}
        self._last_role: list[Role | None] = [None] * n
        self.no_striker_s = dict.fromkeys(Team, 0.0)
        self.multi_striker_s = dict.fromkeys(Team, 0.0)
        self.teammate_contact_s = dict.fromkeys(Team, 0.0)
        self.possession_s = dict.fromkeys(Team, 0.0)
        self.fall_count = {robot_name(r): 0 for r in robots}
        self._was_fallen = [False] * n
        self.goal_times: dict[Team, list[float]] = {team: [] for team in Team}
        self._kickoff_t: float | None = None
        self.first_touch: list[float] = []
        self._spread_sum = dict.fromkeys(Team, 0.0)
        self._spread_n = dict.fromkeys(Team, 0)
        self.detections = 0
        self.detection_errors: list[float] = []
        self.frames = 0
        # Defender path length and jerk: per team, the robot believing itself defender.
        self._def_path = dict.fromkeys(Team, 0.0)
        self._def_prev: dict[Team, Any] = dict.fromkeys(Team)
        self._def_hist: dict[Team, list] = {team: [] for team in Team}
        self._def_jerk_sum = dict.fromkeys(Team, 0.0)
        self._def_jerk_n = dict.fromkeys(Team, 0)
        self._events = events

    # --- per tick -----------------------------------------------------------------------------

    def before_step(self, pitch, t: float, actions) -> None:
        """The loop's hook: one tick's figures from the truth (`pitch`) and the actions being played."""
        self.on_tick(pitch.data, t, actions, pitch.fallen, pitch.contacts, pitch.touches)

    def on_tick(self, data: mujoco.MjData, t: float, actions, fallen: list[bool],
                contacts: tuple[set[tuple[int, int]], set[int]], touches: BallTouches | None = None) -> None:
        """Accumulate one tick: `contacts` are (robot pairs touching, robots on the ball) now;
        `touches`, the ball's touches at every physics step of the period just played (time to first
        touch and possession count them; None: they count the robots on the ball now instead)."""
        dt = 0.0 if self._last_t is None else t - self._last_t
        self._last_t = t
        pairs, ball_touch = contacts
        for team in Team:
            members = [r for r in self.robots if r.slot.team == team]
            if not members:
                continue
            strikers = sum(1 for r in members
                           if actions[self._pos[r.slot]] is not None and actions[self._pos[r.slot]].role == Role.STRIKER)
            if strikers == 0:
                self.no_striker_s[team] += dt
            elif strikers > 1:
                self.multi_striker_s[team] += dt
            if any(self._team[i] == team and self._team[j] == team for i, j in pairs):
                self.teammate_contact_s[team] += dt
            if touches is not None:
                self.possession_s[team] += touches.seconds(self._team == team)
            elif any(self._team[i] == team for i in ball_touch):
                self.possession_s[team] += dt
            field = [r for r in members if r.slot.player != GOALKEEPER_PLAYER]
            if len(field) >= 2:
                xy = data.xpos[[r.trunk_body_id for r in field], :2]
                d = np.sqrt(((xy[:, None, :] - xy[None, :, :]) ** 2).sum(-1))
                k = len(field)
                self._spread_sum[team] += float(d.sum() / (k * (k - 1)))
                self._spread_n[team] += 1
            self._defender(data, team, members, actions, dt)
        if self._kickoff_t is not None:
            # A touch before the restart's placement (at `_kickoff_t`) is not its first touch.
            touched = (t if ball_touch else None) if touches is None else touches.first(self._kickoff_t)
            if touched is not None:
                self.first_touch.append(round(touched - self._kickoff_t, 3))
                self._kickoff_t = None
        for i, r in enumerate(self.robots):
            a = actions[i]
            role = a.role if a is not None else None
            if role is not None and self._last_role[i] is not None and role != self._last_role[i]:
                self.role_switches[robot_name(r)] += 1
                if self._events is not None:
                    self._events.add(t, "role", robot=robot_name(r), old=self._last_role[i].name.lower(),
                                     new=role.name.lower())
            elif role is not None and self._last_role[i] is None and self._events is not None:
                self._events.add(t, "role", robot=robot_name(r), old=None, new=role.name.lower())
            if role is not None:
                self._last_role[i] = role
            if fallen[i] and not self._was_fallen[i]:
                self.fall_count[robot_name(r)] += 1
                if self._events is not None:
                    self._events.add(t, "fall", robot=robot_name(r))
            self._was_fallen[i] = fallen[i]

    def _defender(self, data, team, members, actions, dt) -> None:
        defenders = [r for r in members if actions[self._pos[r.slot]] is not None and actions[self._pos[r.slot]].role == Role.DEFENDER]
        if len(defenders) != 1:
            self._def_prev[team] = None
            self._def_hist[team] = []
            return
        p = data.xpos[defenders[0].trunk_body_id, :2].copy()
        prev = self._def_prev[team]
        if prev is not None and prev[0] == self._pos[defenders[0].slot]:
            self._def_path[team] += float(np.hypot(*(p - prev[1])))
        self._def_prev[team] = (self._pos[defenders[0].slot], p)
        # Jerk from positions sampled every JERK_SAMPLE_S: at the 125 Hz tick rate the trot's
        # body sway would swamp the path's own jerk.
        hist = self._def_hist[team]
        if hist and data.time - hist[-1][0] < JERK_SAMPLE_S - 1e-9:
            return
        hist.append((data.time, p))
        if len(hist) > 4:
            hist.pop(0)
        if len(hist) == 4:
            # Third finite difference of position: jerk, m/s³.
            j = (hist[3][1] - 3 * hist[2][1] + 3 * hist[1][1] - hist[0][1]) / JERK_SAMPLE_S ** 3
            self._def_jerk_sum[team] += float(np.hypot(*j))
            self._def_jerk_n[team] += 1

    # --- moments --------------------------------------------------------------------------------

    def attach_events(self, events) -> None:
        """Where the role and fall events go (none until attached)."""
        self._events = events

    def on_kickoff(self, t: float) -> None:
        self._kickoff_t = t

    def on_restart(self, t: float) -> None:
        self._kickoff_t = t

    def on_goal(self, t: float, team: str) -> None:
        self.goal_times[team].append(round(t, 3))

    def on_camera_frame(self, error: float | None) -> None:
        """A camera frame reached a brain; `error` is how far (m) the ball it estimated from the
        frame lies from the truth at the capture time, None when it estimated none."""
        self.frames += 1
        if error is not None:
            self.on_detection(error)

    def on_detection(self, error: float | None) -> None:
        self.detections += 1
        if error is not None and math.isfinite(error):
            self.detection_errors.append(error)

    # --- the end --------------------------------------------------------------------------------

    def figures(self, t: float, events, names, radio, referee) -> dict[str, Any]:
        minutes = max(t, 1e-9) / 60.0
        teams = [team for team in Team if any(r.slot.team == team for r in self.robots)]
        counters = {team: radio.counters(team).as_dict() for team in teams}
        errors = np.asarray(self.detection_errors)
        switches = sum(self.role_switches.values())
        penalties: dict[str, int] = {}
        for e in events.of_type("penalty"):
            penalties[e["offence"]] = penalties.get(e["offence"], 0) + 1
        return {
            "goal_times": {team: self.goal_times[team] for team in teams},
            "time_to_first_touch_s": self.first_touch,
            "possession_s": {team: round(self.possession_s[team], 2) for team in teams},
            "role_switches": self.role_switches,
            "role_switches_per_minute": round(switches / minutes, 3),
            "seconds_no_striker": {team: round(self.no_striker_s[team], 2) for team in teams},
            "seconds_multiple_strikers": {team: round(self.multi_striker_s[team], 2) for team in teams},
            "teammate_contact_s": {team: round(self.teammate_contact_s[team], 2) for team in teams},
            "pushing_calls": sum(1 for e in events.of_type("penalty") if e["offence"] == "pushing"),
            "teammate_obstructions": len(events.of_type("teammate_obstruction")),
            "penalties": penalties,
            "spread_m": {team: round(self._spread_sum[team] / self._spread_n[team], 3)
                         if self._spread_n[team] else None for team in teams},
            "defender_path_m": {team: round(self._def_path[team], 2) for team in teams},
            "defender_mean_jerk": {team: round(self._def_jerk_sum[team] / self._def_jerk_n[team], 2)
                                   if self._def_jerk_n[team] else None for team in teams},
            "falls": self.fall_count,
            "fallen_robot_penalties": referee.counts["fallen_robot"],
            "ball_outs": len(events.of_type("ball_out")),
            "ball_stuck_restarts": referee.counts["ball_stuck"],
            "messages": counters,
            "detections": {
                "frames": self.frames,
                "detections": self.detections,
                "median_error_m": round(float(np.median(errors)), 3) if errors.size else None,
                "p90_error_m": round(float(np.percentile(errors, 90)), 3) if errors.size else None,
            },
        }
