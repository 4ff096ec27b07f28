"""One match: the world, every robot's brain, the radio and the referee, stepped in game time.

`run(config, out_dir)` is the function to call from Python (it plays a match as a
session, `switchsim.session`: outputs, signals, summary); `switchsim run` is its
command-line face. Game time never depends on wall time: the same
configuration and seed give the same match, bit for bit.

Rates (docs/architecture.md, "Rates"): physics every `physics.timestep`; servo targets every control
tick (`control_hz`, 125 Hz); brains, sensing and referee once every
`motion_frames` control ticks (31.25 Hz by default); head cameras when a frame
is due (`camera_hz`); radio rounds at the coordination's message rate.

A tick is sense -> think -> referee -> step, the parts wired here and described
in docs/match-loop.md; `Match.timings` holds the wall seconds per stage.
"""

from __future__ import annotations

from typing import Any, Callable, Sequence

import mujoco
import numpy as np

import models
from arena import composer
from arena.dimensions import DEFAULT_FIELD, Team
from coordination.radio import Radio
from switchsim import outputs, referee as referee_lib, report, sensing, stats as stats_lib
from switchsim.config import Config, physics_options
from switchsim.hooks import Hook, Hooks
from switchsim.physics_thread import PhysicsThread
from switchsim.pitch import Pitch
from switchsim.report import format_summary  # noqa: F401 - re-exported for older callers
from switchsim.stepper import PeriodStepper, SimulationError  # noqa: F401 - SimulationError re-exported
from switchsim.stopwatch import STAGES, Stopwatch  # noqa: F401 - STAGES re-exported
from switchsim.team import TeamThinking, build_brains
from switchsim.trace import TraceRecorder


class Match:
    """A match ready to play. Build it, optionally script it, then `play()`.

    Args:
      config: the whole configuration (validated).
      events: where events go (an `outputs.EventLog`); a fresh in-memory one if None.
      dump_camera: folder for sample head-camera frames (camera level only), or None.
      scenario: a `switchsim.scenario.Scenario` whose actions are played as their times come.
      hooks: further parts of the loop (`switchsim.hooks.Hook`), called after the match's own.
      stopwatch: the stage timings (a fresh `Stopwatch` if None).
      physics_worker: runs the physics beside the brains with `match.physics_thread` (a
        `PhysicsThread` if None; an `InlineWorker` steps it first, on this thread).
    """

    def __init__(self, config: Config, events: outputs.EventLog | None = None, dump_camera=None, *,
                 scenario=None, hooks: Sequence[Hook] = (), stopwatch: Stopwatch | None = None,
                 physics_worker=None):
        self.config = config
        mc = config.match
        self.rng = np.random.default_rng(mc.seed)  # The match's one random generator.
        self.dims = DEFAULT_FIELD
        sizes = mc.team_sizes
        self.world = composer.compose(blue=sizes[Team.BLUE], red=sizes[Team.RED], dims=self.dims,
                                      robot=models.robot_model(mc.robot), contacts=config.physics.contacts)
        self.model = self.world.model
        composer.set_physics_options(self.model, **physics_options(config.physics))
        self.data = mujoco.MjData(self.model)
        self.robots = [self.world.indices[s] for s in self.world.robots]
        self.events = events or outputs.EventLog()
        self.radio = Radio(config.radio, self.rng)
        self.sensors = sensing.Sensing(self.model, self.robots, mc, self.dims, self.rng, dump_camera,
                                       robot=self.world.robot_model)
        # The particle filters' own children, spawned after the sensing's so those stay as they were.
        rngs = self.rng.spawn(len(self.robots)) if mc.localisation_level == "camera" else None
        self.brains = build_brains(config, self.robots, self.radio, self.dims, rngs)
        self.referee = referee_lib.Referee(self.dims, [(s.team, s.player) for s in self.world.robots],
                                           mc.rules, stuck_ball_s=mc.stuck_ball_s)
        self.stats = stats_lib.MatchStats(self.robots, self.dims, self.events)
        self.hooks = Hooks()
        self.pitch = Pitch(self.world, self.data, self.dims, self.events, self.hooks, self.sensors.true_pose,
                           fallen=self.sensors.last_fallen)
        self.names = self.pitch.names
        self.sensors.placements = self.pitch.announced  # Shared: the pitch writes, the sensing hands over.
        self.stopwatch = stopwatch or Stopwatch()
        self.trace = TraceRecorder(self.robots, self.world.ball_qpos, self.sensors.true_pose, self.pitch.score,
                                   mc.trace_hz)
        worker = physics_worker or (PhysicsThread() if mc.physics_thread else None)
        self.stepper = PeriodStepper(self.model, self.data, self.robots, self.world.home.ctrl, mc.motion_frames,
                                     config.control_every, self.trace, self.stopwatch, mc.physics_thread, worker,
                                     touches=self.pitch.touches)
        self.team = TeamThinking(self.robots, self.brains, self.radio, self.referee.is_penalised, self.pitch.dead,
                                 self.sensors, self.stats, self.stopwatch)
        script = [scenario.script(self.stepper.holds, self.radio, self.referee)] if scenario is not None else []
        # Order matters at `before_step`: the referee rules, then the stats count the tick.
        self.hooks.extend([*script, self.stepper, self.team, self.referee, self.stats, *hooks])
        self.kickoff()
        self.stepper.frames[:] = self.data.ctrl  # The first period plays the kick-off posture.

    # --- The world, by hand (the referee's teleports; a scenario's) -----------------------------

    def place_ball(self, x: float, y: float) -> None:
        """Referee: put the ball at rest at (x, y) on the carpet (world frame)."""
        self.pitch.place_ball(x, y)

    def place_robot(self, i: int, x: float, y: float, heading: float, announced: bool = True) -> None:
        """Referee: stand robot i at (x, y, heading) (world frame) in its home posture, at rest
        (`announced` False: a kidnap, the robot is not told)."""
        self.pitch.place_robot(i, x, y, heading, announced=announced)

    def off_field_position(self, i: int) -> tuple[float, float, float]:
        """Where penalised robot i waits, out of play."""
        return referee_lib.off_field_position(i, self.dims)

    def kill(self, i: int) -> None:
        """Scenario: robot i stops for good — no brain, no messages; its servos hold the standing pose."""
        self.pitch.kill(i)

    def kickoff(self) -> None:
        """Referee: every robot to its kick-off pose and the ball to the centre spot."""
        self.pitch.kickoff()

    @property
    def actions(self) -> list:
        """Every robot's action being played (None: killed, or none yet)."""
        return self.team.actions

    @property
    def score(self) -> dict[str, int]:
        return self.pitch.score

    @property
    def timings(self) -> dict[str, float]:
        """Wall seconds per stage (`switchsim.stopwatch.STAGES`); `stopwatch.reset()` zeroes them."""
        return self.stopwatch.seconds

    # --- The loop -------------------------------------------------------------------------------

    @property
    def tick_dt(self) -> float:
        """Game seconds one `tick()` advances: `motion_frames` control ticks."""
        return self.config.match.motion_frames * self.config.control_every * self.model.opt.timestep

    def tick(self) -> None:
        """One brain period: sense, think, referee, then the physics through `motion_frames` control
        ticks, a row of servo targets each. With `match.physics_thread` the physics of this period
        runs on a worker thread while the brains think about its first instant (from copies:
        nothing here touches the data meanwhile); what they decide is played in the next period."""
        t = self.data.time
        self.hooks.before_tick(self.pitch, t, self.stopwatch)
        if self.pitch.ended:
            return
        stepper, team = self.stepper, self.team
        if stepper.pipelined:
            self._before_step(t, team.actions)  # Referee at t, then the frames decided one period ago.
            percepts = self._sense(t)
            upcoming = stepper.next_frames
            upcoming[:] = stepper.frames[-1]  # Robots without a brain keep the targets they end with.
            stepper.play(stepper.frames, team.actions, concurrently=lambda: team.think_ahead(percepts, t, upcoming))
            stepper.swap()
            team.advance()
        else:
            percepts = self._sense(t)
            stepper.frames[:] = self.data.ctrl  # Robots without a brain (killed) keep their last targets.
            team.think(percepts, t, stepper.frames)
            self._before_step(t, team.actions)
            stepper.play(stepper.frames, team.actions)
        stepper.check_stable()
        self.hooks.after_step(self.pitch, self.data.time, self.stopwatch)

    def _sense(self, t: float) -> list:
        sw, render_before = self.stopwatch, self.sensors.render_seconds
        sw.start()
        percepts = self.sensors.sense(self.data, t, self.brains)
        sw.lap("sensing")
        sw.move("sensing", "rendering", self.sensors.render_seconds - render_before)
        return percepts

    def _before_step(self, t: float, actions: list) -> None:
        self.stopwatch.start()
        self.pitch.look()
        self.stopwatch.lap("referee")
        self.hooks.before_step(self.pitch, t, actions, self.stopwatch)

    # --- A whole match ----------------------------------------------------------------------

    def play(self, duration_s: float | None = None, progress: bool = False,
             on_tick: Callable[["Match"], None] | None = None) -> None:
        """Play for `duration_s` game seconds (default: the configured length), or until a scenario ends."""
        duration_s = self.config.match.duration_s if duration_s is None else duration_s
        bar = report.GameProgress(duration_s) if progress else None
        for _ in range(int(round(duration_s / self.tick_dt))):
            if on_tick is not None:
                on_tick(self)
            self.tick()
            if self.pitch.ended:
                break
            if bar is not None:
                bar.show(self.data.time)
        if bar is not None:
            bar.close()

    def close(self) -> None:
        """Free the head cameras (their GL context and thread) and the physics thread; the match can
        no longer be played."""
        self.sensors.close()
        self.stepper.close()

    def summary(self) -> dict[str, Any]:
        """The figures of the match so far (the `summary.json` body, without run metadata)."""
        fig = self.stats.figures(self.data.time, self.events, self.names, self.radio, self.referee)
        fig["goals"] = dict(self.score)
        return fig


def run(config: Config, out_dir=None, progress: bool = False, dump_camera=None,
        scenario=None) -> dict[str, Any]:
    """Play one match and return its summary; with `out_dir`, also write its outputs there
    (`switchsim.session.run`, which says what the summary holds and what Ctrl-C does)."""
    from switchsim import session  # The session builds a Match: imported here, not at the top.
    return session.run(config, out_dir, progress, dump_camera, scenario)
