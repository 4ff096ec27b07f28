"""The per-robot player loop ("brain"): observation in, servo targets and a radio message out.

A brain thinks once every `motion_frames` control ticks (by default 4 ticks of
8 ms: 31.25 Hz) and hands the servos that many motion frames at once, as the
ERS-7's OPEN-R effector commands do. Each time it:
0. localises (under `localisation = "camera"`): odometry from the walk's
   command moves its particle filter, the landmarks in a new camera frame
   weigh it (`controllers.localiser.SelfLocaliser`); the estimate replaces
   the pose the sensing gave none of;
1. perceives: a camera frame → blob detector → ball estimate from the head's
   forward kinematics → temporal filter (at the `oracle`/`global` levels a
   ball percept replaces the image; the rest of the code is the same);
2. listens: feeds received teammates' messages to its `WorldModel`;
3. on each 5 Hz round: broadcasts its own pose, ball and role, and decides its
   role from its own model (robots may disagree);
4. acts: the skill registered for its role (`controllers.role_skills`:
   goalkeeper, striker, or walking to the role's ideal position) gives a walk
   command; the head tracks the ball or scans; the walk turns both into 15
   joint targets per motion frame — unless the robot is down, when the
   get-up sequence drives the joints.

A brain sees only its `Observation`: never the simulator's ball
(docs/architecture.md, "Perception levels").
"""

from __future__ import annotations

import math
import time
from typing import Mapping

import numpy as np

from arena.dimensions import BALL_RADIUS, GOALKEEPER_PLAYER, FieldDimensions
from controllers import head as head_lib
from controllers import role_skills as role_skills_lib
from controllers import walk as walk_lib
from controllers.ball_gaze import CentringHeadTracker
from controllers.getup import GetUp
from controllers.kicks import MotionPlayer
from controllers.localiser import SelfLocaliser
from controllers.observation import Action, Observation
from controllers.walk import OmniWalk, WalkCommand
from coordination.config import DECIDE_EVERY_MESSAGE, CoordinationConfig
from coordination.roles import Role
from coordination.world_model import WorldModel
from localisation import odometry as odometry_lib
from perception.ball_estimate import (BallEstimate, EstimateConfig, camera_in_robot, estimate_ball,
                                      expected_in_view)
from perception.ball_filter import BallFilter
from perception.colour_table import convert_frame, default_table
from perception.detector import BallDetector

ORACLE_COVARIANCE = 0.05 ** 2  # m² per axis assumed for an oracle percept.
SCAN_START = 0.75  # Fraction of the head scan's period it starts at: near, straight ahead (`HeadScan`).
# Seconds the head leaves alone a team ball it looked at and did not find: one whole scan (`HeadScan`'s
# 3-s period), so the search sweeps the field once before it trusts that spot again.
GAZE_REFUTED_S = 3.0
# The search's first looks, held still before the sweep (`HeadScan`) starts: (seconds, neck tilt in
# degrees), straight ahead. A ball just lost from view, or put down, most likely lies in front; a
# sweep that starts there moves on before the head (coming from wherever it looked) has arrived
# and while the picture is still blurred by the head's turn (the held robots' trace:
# docs/coordination.md, "Diagnosis"). Near (0.1-0.55 m in view) then far (0.35 m to the horizon).
GLANCES = ((0.35, -45.0), (0.3, -10.0))
# Radians: a search look's clock starts when the neck's tilt and pan readings are this near the look's
# angles (`[coordination] glance_on_arrival`): the ball's picture is sharp once the head has stopped.
# The pan's travel from its limit to straight ahead (1.5 rad) took longer than the 0.35-s near look
# (the held robots' trace, docs/coordination.md, "Fifth round"); 0.1 rad is a sixth of the picture's width.
GLANCE_ARRIVED = 0.1
PAN_REACH = float(walk_lib.HEAD_UPPER[1])  # Radians: the head pan's limit either side (symmetric).
GLANCE_WAIT_S = 0.6  # Seconds a search's looks wait in all, at most, for the head to arrive (a blocked head).


class Brain:
    """One robot's player loop.

    Args:
      team: its `arena.dimensions.Team` (or the same name as a string: "blue" or "red").
      player: its number (1 is the goalkeeper).
      team_size: robots in its team.
      coordination: its team's coordination configuration (strategy, REC, rates…).
      perception: "camera", "oracle" or "global".
      dims: the field.
      control_dt: seconds per motion frame (the control tick).
      motion_frames: motion frames per `think` call: the brain thinks every
        `motion_frames * control_dt` seconds.
      estimate: the ball estimate's noise model; give it the robot's self-localisation noise so the
        filter does not mistake pose jitter for a moving ball.
      skill_registry: which skill plays each role (`controllers.role_skills.ROLE_SKILLS` by default).
      camera_model: the camera model its frames come through ("ers7" or "ideal"): picks the colour
        table calibrated on such frames (`perception.colour_table.default_table`).
      localisation: "camera" (its own particle filter: `controllers.localiser`), or "noisy" /
        "truth" (the observation's pose is used as given).
      localisation_rng: the particle filter's own random generator (camera localisation).
      active_vision: under camera localisation, glance at landmarks when the pose is uncertain.
      trunk_motion_test: under camera localisation, leave the walk's odometry out while the trunk
        does not move (`controllers.trunk_motion`).
      landmark_scan: under camera localisation with active vision, a lost robot scans the whole
        pan for landmarks (`controllers.head.LandmarkGlance`'s `scan`).
      landmark_variety_s: under camera localisation with active vision, a robot whose frames over this
        many seconds showed landmarks in one direction only (spread less than 45°) glances at one that
        widens it (`LandmarkGlance`'s `variety_s`; 0: off).
      ball_reanchor: under camera localisation, move the own ball belief with each correction of the
        pose estimate (`perception.ball_filter.BallFilter.reanchor`): the ball stays where the camera
        put it relative to the robot.
      augmented_resetting: under camera localisation, the filter also resets when its frame evidence
        falls from its usual level (`localisation.mcl_config.MCLConfig.augmented`).

    Attributes:
      world_model: its model of its team (`coordination.world_model.WorldModel`): teammates'
        messages, the shared ball, the role allocation.
    """

    def __init__(self, team: str, player: int, team_size: int, coordination: CoordinationConfig,
                 perception: str, dims: FieldDimensions, control_dt: float = walk_lib.CONTROL_DT,
                 estimate: EstimateConfig | None = None, motion_frames: int = 1,
                 skill_registry: Mapping[Role, role_skills_lib.RoleSkillFactory] | None = None,
                 camera_model: str = "ers7", localisation: str = "noisy",
                 localisation_rng: np.random.Generator | None = None, active_vision: bool = True,
                 trunk_motion_test: bool = True, landmark_scan: bool = False, ball_reanchor: bool = True,
                 landmark_variety_s: float = 0.0, augmented_resetting: bool = False):
        if not (isinstance(motion_frames, int) and motion_frames >= 1):
            raise ValueError(f"motion_frames={motion_frames!r} must be a positive integer")
        self.team, self.player = team, player
        self.perception = perception
        self.dims = dims
        self.control_dt = control_dt
        self.motion_frames = motion_frames
        think_dt = control_dt * motion_frames
        # Spread the team's broadcasts over the round so they do not all leave in one tick.
        phase = (player - 1) / max(team_size, 1) * coordination.message_period
        self.world_model = WorldModel(team, player, coordination, dims, send_phase=phase)
        self.detector = BallDetector(table=default_table(camera_model))
        self.estimate_config = estimate or EstimateConfig()
        self.filter = BallFilter()
        self.walk = OmniWalk(control_dt=control_dt)
        self.getup = GetUp(self.walk.stand_targets(), control_dt=control_dt)
        self.kick_player = MotionPlayer(control_dt=control_dt)  # Plays the kicks a role skill asks for.
        self.kicks_played: dict[str, int] = {}  # Kick name -> times started, for studies of play.
        # Centres the ball in the picture, so a frame without it says the ball has gone (`ball_gaze`).
        self.head_tracker = CentringHeadTracker(control_dt=think_dt, centre=coordination.centring_tracker)
        self._glances = GLANCES if coordination.search_glances else ()
        self._gaze_give_up = coordination.gaze_give_up
        self._glance_on_arrival = coordination.glance_on_arrival
        self._gaze_in_reach = coordination.gaze_in_reach
        self._glance_wait_s = 0.0  # Seconds the current search look has waited for the head to arrive.
        # The search starts near and straight ahead: a ball lost from view in front of the robot
        # (or put down there) is found at once instead of after a far sweep.
        self.head_scan = head_lib.HeadScan(control_dt=think_dt, start=SCAN_START)
        self.role_skills = role_skills_lib.build_role_skills(  # Role -> the skill instance that plays it.
            dims, role_skills_lib.ROLE_SKILLS if skill_registry is None else skill_registry)
        self.last_detection = None
        self.detect_seconds = 0.0  # Wall time in the detector, for the match's stage timings.
        # CPU time of the brain's thread (`time.thread_time`: the head cameras render on another one)
        # converting frames to YUV cells (once a frame, for the ball's and the landmarks' colour tables)
        # and in the ball detector: the localisation bench's cost row.
        self.convert_cpu = 0.0
        self.detect_cpu = 0.0
        self.frames_converted = 0
        self.last_estimate: BallEstimate | None = None
        self.role: Role | None = Role.GOALKEEPER if player == GOALKEEPER_PLAYER else None
        self._ctrl = self.walk.stand_targets()
        self._stand = np.tile(self._ctrl, (motion_frames, 1))
        self._stand.setflags(write=False)
        self._belief = None
        self.localiser = (SelfLocaliser(team, dims, camera_model, localisation_rng, think_dt, active_vision,
                                        trunk_motion_test=trunk_motion_test, landmark_scan=landmark_scan,
                                        landmark_variety_s=landmark_variety_s,
                                        augmented_resetting=augmented_resetting)
                          if localisation == "camera" else None)
        # The team ball the head looks at while the robot's own ball is lost, the frames it should have
        # been seen there and was not, and (time, spot) of the last such spot given up.
        self._gaze: tuple[float, float] | None = None
        self._gaze_misses = 0
        self._gaze_refuted: tuple[float, tuple[float, float]] | None = None
        self.gaze_refuted = 0  # Team-ball spots given up so far (a count, for diagnosis).
        self._search_s = 0.0  # Seconds the head has searched (scanned) since it last had a ball to look at.
        self._search_restart = coordination.search_restart
        self._team_ball_known = False  # Whether the last think had a team ball (own or teammates').
        self._think_dt = think_dt
        self._ball_reanchor = bool(ball_reanchor)
        self._anchor: tuple[float, tuple[float, float, float]] | None = None  # (t, pose) of the last think.

    def reset(self) -> None:
        """After a referee's placement: stand, forget the walk's state (beliefs and team model stay)."""
        self.walk.reset()
        self.getup.reset()
        self.kick_player.stop()
        self._ctrl = self.walk.stand_targets()
        if self.localiser is not None:
            self.localiser.placed_by_hand()

    # --- the tick ---------------------------------------------------------------------------

    def finish(self, action: Action, ctrl: np.ndarray) -> None:
        """Give a `think` action its joint targets (computed from `action.motion`, maybe with a team's)."""
        action.ctrl = ctrl
        action.motion = None
        self._ctrl = ctrl[-1]

    def think(self, obs: Observation) -> Action:
        """Think once. When the robot walks, the action carries the walk's plan in `motion` and no
        `ctrl` yet; `walk.joint_targets` of several brains' plans, then `finish`, complete it
        (`switchsim.team` does this for all robots at once)."""
        t = obs.t
        pose_std = None
        cells = self._convert(obs.frame)
        if self.localiser is not None:
            pose_std = self.localiser.localise(obs, self.walk, self.getup.down, cells)
            self._reanchor(obs)
        elif obs.pose is None:
            raise ValueError(f"{self.team}/{self.player}: the observation has no pose; a brain under camera "
                             "localisation (localisation='camera') estimates its own")
        belief = self._perceive(obs, cells)
        heard = False
        for message in obs.messages:
            heard |= self.world_model.ingest(message, t)
        belief = self._supersede(t, belief)
        ball = tuple(belief.position) if belief is not None and belief.known else None
        own_age = belief.age if belief is not None else math.inf
        self.world_model.update_own(t, obs.pose, ball, ball_age=own_age if ball is not None else 0.0,
                                    ball_confidence=belief.confidence if ball is not None else None,
                                    pose_std=pose_std)
        action = self._decide(obs, t, ball, heard)
        action.pose, action.pose_std = obs.pose, pose_std
        if self.localiser is not None:
            self.localiser.moved(action.motion is not None)
        return action

    def _decide(self, obs: Observation, t: float, ball, heard: bool) -> Action:
        message = None
        if self.world_model.broadcast_due(t):
            message = self.world_model.make_message(t)
        if message is not None or (heard and self.world_model.config.decide_on == DECIDE_EVERY_MESSAGE):
            # Decide on every message round, sent or heard: robots holding the same messages
            # compute the same allocation, so they agree as soon as the news has spread.
            self.role = self.world_model.decide(t)
        if obs.penalised:
            self.walk.reset()
            self.kick_player.stop()
            return Action(ctrl=self._stand, message=None, role=self.role, ball=ball)

        down = self._get_up(obs)
        if down is not None:
            self.kick_player.stop()
            return Action(ctrl=down, message=message, role=self.role, ball=ball, fallen=True)
        if self.kick_player.playing:
            return Action(ctrl=self._kick_frames(), message=message, role=self.role, ball=ball)

        shared = self.world_model.shared_ball(t)
        team_ball = ball if ball is not None else (shared.position if shared is not None else None)
        if self._search_restart and team_ball is None and self._team_ball_known:
            self._restart_search()
        self._team_ball_known = team_ball is not None
        command, target = self._act(obs, team_ball)
        skill = self.role_skills.get(self.role) if self.role is not None else None
        kick = skill.take_motion() if hasattr(skill, "take_motion") else None
        if kick is not None:
            # The role skill asked for a kick: its keyframes drive the servos until it ends.
            self.kick_player.start(kick, self._ctrl)
            self.kicks_played[kick.name] = self.kicks_played.get(kick.name, 0) + 1
            return Action(ctrl=self._kick_frames(), message=message, role=self.role, target=target, ball=ball)
        head = getattr(skill, "head", None)
        if head is None:
            # The tracker's step deferred: `walk.joint_targets` computes the team's together (`controllers.head_aim`).
            head = self._head(obs, ball if ball is not None else self._gaze_at(t, team_ball, obs.pose), later=True)
        plan = self.walk.plan_frames(command, self.motion_frames, head=head, roll=obs.trunk_roll,
                                     pitch=obs.trunk_pitch, yaw_rate=obs.yaw_rate)
        return Action(ctrl=None, message=message, role=self.role, target=target, ball=ball, motion=plan)

    def _kick_frames(self) -> np.ndarray:
        """The playing kick's next motion frames; the walk starts again from standing when it ends."""
        frames = self.kick_player.frames(self.motion_frames)
        self._ctrl = frames[-1]
        self.walk.reset()
        return frames

    def _supersede(self, t: float, belief):
        """Drop an own belief unconfirmed for `supersede_after` when a teammate near the ball has
        seen it since, elsewhere (`WorldModel.fresher_sighting`): the ball has moved."""
        cfg = self.world_model.config
        if belief is None or not belief.known or belief.age < cfg.supersede_after:
            return belief
        if self.world_model.fresher_sighting(t, (float(belief.position[0]), float(belief.position[1])),
                                             belief.last_seen) is None:
            return belief
        self.filter.drop()
        self._belief = self.filter.belief(t)
        return self._belief

    def _reanchor(self, obs: Observation) -> None:
        """Move the own ball belief with the pose estimate's correction since the last think: the pose
        the last think ended at, moved by this period's odometry, against the estimate now
        (`BallFilter.reanchor`). Not after a referee's placement (the robot itself was moved)."""
        last, self._anchor = self._anchor, (obs.t, obs.pose)
        if last is None or not self._ball_reanchor or obs.placed is not None:
            return
        predicted = odometry_lib.compose(last[1], self.localiser.odometry.since(last[0]))
        self.filter.reanchor(predicted, obs.pose)

    def _get_up(self, obs: Observation) -> np.ndarray | None:
        """The get-up sequence's motion frames while the robot is down, else None.

        The sequence advances one control tick per frame; if it finishes inside
        this buffer, its last target (the standing pose) fills the rest.
        """
        first = self.getup.step(obs.trunk_quat, self._ctrl)
        if first is None:
            return None
        frames = [first]
        for _ in range(self.motion_frames - 1):
            nxt = self.getup.step(obs.trunk_quat, frames[-1])
            frames.append(frames[-1] if nxt is None else nxt)
        self._ctrl = frames[-1]
        return np.array(frames)

    def _gaze_at(self, t: float, team_ball, pose=None) -> tuple[float, float] | None:
        """The team ball for the head to look at, or None to scan: not a spot this robot looked at
        within `GAZE_REFUTED_S` and did not find the ball (its teammates' estimate is wrong there;
        staring at it, the robot would never find a ball lying elsewhere, maybe at its feet)."""
        gaze = None if team_ball is None else (float(team_ball[0]), float(team_ball[1]))
        if gaze is not None and pose is not None and self._gaze_in_reach and not _in_reach(pose, gaze):
            gaze = None  # Behind the robot: the head cannot look there; it searches what it can see.
        refuted = self._gaze_refuted
        if gaze is not None and refuted is not None and t - refuted[0] < GAZE_REFUTED_S and \
                math.hypot(gaze[0] - refuted[1][0], gaze[1] - refuted[1][1]) <= self.world_model.config.fusion_gate:
            gaze = None
        if gaze is None or self._gaze is None or \
                math.hypot(gaze[0] - self._gaze[0], gaze[1] - self._gaze[1]) > self.world_model.config.fusion_gate:
            self._gaze_misses = 0  # Another spot: the count starts again.
        self._gaze = gaze
        return gaze

    def _head(self, obs: Observation, ball, later: bool = False):
        """Track the ball while it is believed somewhere (glancing at a landmark now and then when
        the pose is uncertain, under camera localisation); scan for it otherwise. `later`: a
        tracker's step comes back deferred (`CentringHeadTracker.step_later`), for the walk's plan."""
        track = self.head_tracker.step_later if later else self.head_tracker.step
        if ball is not None:
            self.head_scan.reset()
            self._search_s = 0.0
            self._glance_wait_s = 0.0
            self.head_tracker.set_trunk(obs.trunk_height, obs.trunk_roll, obs.trunk_pitch)
            landmark = self.localiser.glance(obs.t, obs.pose) if self.localiser is not None else None
            if landmark is not None:
                return track(obs.pose, landmark)
            return track(obs.pose, (ball[0], ball[1], BALL_RADIUS))
        # Searching, the head looks low; a robot unsure of itself glances at a landmark now and then.
        landmark = self.localiser.glance(obs.t, obs.pose) if self.localiser is not None else None
        if landmark is not None:
            self.head_tracker.set_trunk(obs.trunk_height, obs.trunk_roll, obs.trunk_pitch)
            return track(obs.pose, landmark)
        elapsed = self._search_s
        for seconds, tilt in self._glances:
            if elapsed < seconds:
                angles = head_lib.clip_head((math.radians(tilt), 0.0, 0.0))
                self.head_tracker.angles = angles.copy()
                if self._glance_on_arrival and self._glance_wait_s < GLANCE_WAIT_S \
                        and not self._head_at(obs, angles):
                    self._glance_wait_s += self._think_dt  # Still travelling: the look's clock waits.
                else:
                    self._search_s += self._think_dt
                return angles
            elapsed -= seconds
        self._search_s += self._think_dt
        return self.head_scan.step()

    def _restart_search(self) -> None:
        """Start the search over from its first look (near, straight ahead): the team has just lost
        the ball (`[coordination] search_restart`). Nobody sees it where it was, so it was moved, most
        likely put or pushed before a robot; a sweep carried on from where it was may be in its far
        half and pass over a ball at the feet (the held robots' trace, docs/coordination.md)."""
        self.head_scan.reset()
        self._search_s = 0.0
        self._glance_wait_s = 0.0

    @staticmethod
    def _head_at(obs: Observation, angles) -> bool:
        """Whether the neck's tilt and pan encoders read within `GLANCE_ARRIVED` of `angles`."""
        return (abs(float(obs.joints[12]) - float(angles[0])) <= GLANCE_ARRIVED
                and abs(float(obs.joints[13]) - float(angles[1])) <= GLANCE_ARRIVED)

    # --- perception --------------------------------------------------------------------------

    def _convert(self, frame):
        """A camera frame's colour codes (`colour_codes`; YUV cells for a ball table of more bits),
        converted once for the ball's and the landmarks' tables (or None)."""
        if self.perception != "camera" or frame is None or self.detector.table is None:
            return None
        t0, c0 = time.perf_counter(), time.thread_time()
        # An ERS-7 frame is YUV already.
        cells = convert_frame(frame.yuv, self.detector.table.bits)
        self.frames_converted += 1
        self.convert_cpu += time.thread_time() - c0
        self.detect_seconds += time.perf_counter() - t0  # The ball's stage did this conversion before.
        return cells

    def _perceive(self, obs: Observation, cells=None):
        if self.perception == "camera":
            frame = obs.frame
            if frame is None:
                return self._belief
            t0, c0 = time.perf_counter(), time.thread_time()
            detection = self.detector.detect(None if cells is not None else frame.image, cells)
            self.detect_cpu += time.thread_time() - c0
            self.detect_seconds += time.perf_counter() - t0
            self.last_detection = detection
            # The head's pose when the image was taken, not now: the frame may arrive late.
            camera = self.localiser.camera_for(frame) if self.localiser is not None else None
            if camera is None:  # Not already computed by the localiser for this frame.
                neck_tilt, head_pan, head_nod = frame.joints[12:15]
                camera = camera_in_robot(neck_tilt, head_pan, head_nod, frame.trunk_height,
                                         frame.trunk_roll, frame.trunk_pitch)
            estimate = None
            if detection is not None:
                estimate = estimate_ball(detection, camera, frame.pose, config=self.estimate_config)
            # No ball where the belief says it lies, in plain view: evidence that it has gone.
            belief = self._belief
            in_view = (estimate is None and belief is not None and belief.known
                       and expected_in_view(belief.position, camera, frame.pose))
            self.last_estimate = estimate
            refuted = self.filter.refuted
            self._belief = self.filter.update(frame.t, estimate, expected_in_view=in_view)
            if self.filter.refuted != refuted:
                # Teammates' sightings of it there, heard late, must not bring it back.
                self.world_model.refute(frame.t, (float(belief.position[0]), float(belief.position[1])))
            self._check_gaze(frame.t, estimate, camera, frame.pose)
            return self._belief
        percept = obs.ball_percept
        estimate = None
        if percept is not None:
            x, y, heading = obs.pose
            dx, dy = percept.xy[0] - x, percept.xy[1] - y
            c, s = math.cos(heading), math.sin(heading)
            rx, ry = c * dx + s * dy, -s * dx + c * dy
            distance = math.hypot(rx, ry)
            estimate = BallEstimate(
                robot_xy=np.array([rx, ry]), distance=distance, bearing=math.atan2(ry, rx),
                field_xy=np.array(percept.xy, dtype=float),
                covariance=np.eye(2) * (ORACLE_COVARIANCE if self.perception == "oracle" else 1e-6),
                confidence=percept.confidence, range_size=distance, range_ground=distance,
                range_fused=distance)
        self.last_estimate = estimate
        self._belief = self.filter.update(obs.t, estimate)
        return self._belief

    def _check_gaze(self, t: float, estimate, camera, pose) -> None:
        """With its own ball lost the head looks at the team ball (`_gaze_at`); a frame that should
        show it there and shows no ball is evidence against it, and `refute_after_misses` such frames
        (as for the own ball, `BallFilter`) give the spot up for the head, which scans."""
        if not self._gaze_give_up:
            return
        if estimate is not None or self._gaze is None or (self._belief is not None and self._belief.known):
            self._gaze_misses = 0 if estimate is not None else self._gaze_misses
            return
        if not expected_in_view(self._gaze, camera, pose):
            return
        self._gaze_misses += 1
        if self._gaze_misses >= self.filter.config.refute_after_misses:
            # The head alone gives the spot up: refuting it in the world model too emptied the shared
            # ball until the next teammate message, and the robot's row flipped between the team
            # ball's distance and `lost_ball_distance` (open play, camera: 48 role changes a minute).
            self._gaze_refuted = (t, self._gaze)
            self._gaze_misses = 0
            self.gaze_refuted += 1

    # --- behaviour ------------------------------------------------------------------------------

    def _act(self, obs: Observation, ball) -> tuple[WalkCommand, tuple[float, float, float] | None]:
        """The skill registered for the current role; standing still before the first allocation."""
        if self.role is None:
            return role_skills_lib.idle()
        return self.role_skills[self.role].act(
            role_skills_lib.RoleInput(pose=obs.pose, ball=ball, t=obs.t, world_model=self.world_model))


def _in_reach(pose, point) -> bool:
    """Whether the head's pan can turn the camera to `point` from `pose` (its bearing within the pan's limit)."""
    bearing = math.atan2(point[1] - pose[1], point[0] - pose[0]) - pose[2]
    return abs(math.atan2(math.sin(bearing), math.cos(bearing))) <= PAN_REACH
