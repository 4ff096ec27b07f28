"""The physics of one brain period: `motion_frames` control ticks, one row of servo targets each.

The whole period goes to MuJoCo as one `rollout` call, warm-started from the
live data: the same numbers as `mj_step` row by row (a test checks it, bit for
bit), with the GIL released throughout, so with `match.physics_thread` it runs
on a worker thread (`switchsim.physics_thread`) while the brains think. Trace
records that fall due inside the period are read back from the states the
rollout returns, and so is every step's sensor data, for the ball's touches
(`switchsim.contacts.BallTouches`). A scenario's hold acts between steps, in
Python: then the period is stepped tick by tick on this thread.
"""

from __future__ import annotations

from typing import Callable

import mujoco
import numpy as np
from mujoco import rollout as mujoco_rollout

from switchsim.contacts import BallTouches
from switchsim.hooks import Hook
from switchsim.physics_thread import InlineWorker, PhysicsThread
from switchsim.stopwatch import Stopwatch
from switchsim.trace import TraceRecorder

_FULL_PHYSICS = mujoco.mjtState.mjSTATE_FULLPHYSICS


class SimulationError(RuntimeError):
    """The physics became unstable (a MuJoCo warning or a non-finite state)."""


class Holds:
    """A scenario's "hold" (the paper's robots held in boxes): the trunk stays put, the legs move.

    The hold puts the trunk back after every physics step, so MuJoCo's accelerometer, computed at
    the step's start from the free trunk's dynamics, read the trunk falling or pushed by its legs
    (near free fall, a held robot's attitude filter kept a stale tilt: docs/coordination.md, "Fifth
    round"). A trunk held in a box is at rest: its accelerometer feels only the support's reaction
    to gravity. `apply` writes that reading (the site's frame, from the held pose) into the held
    robots' accelerometer slots, so the body sensors' model adds its noise to what a held ERS-7 reads.

    Args:
      data: the match's data.
      robots: the robots' handles, in the match's robot order.
      model: the match's model (to find each robot's accelerometers); None leaves the readings alone.
    """

    def __init__(self, data: mujoco.MjData, robots, model: mujoco.MjModel | None = None):
        self.data, self.robots = data, robots
        self._poses: dict[int, np.ndarray] = {}  # Robot -> its trunk's qpos[0:7] while held.
        # Robot -> [(sensordata address, site id)] of its accelerometers.
        self._accels: dict[int, list[tuple[int, int]]] = {}
        self._support = np.zeros(3)  # The support's reaction to gravity, world frame (m/s²).
        if model is not None:
            self._support = -np.asarray(model.opt.gravity, dtype=float)
            accels = {int(model.sensor_adr[k]): int(model.sensor_objid[k]) for k in range(model.nsensor)
                      if model.sensor_type[k] == mujoco.mjtSensor.mjSENS_ACCELEROMETER}
            for i, r in enumerate(robots):
                self._accels[i] = [(adr, accels[adr]) for adr in sorted(accels)
                                   if any(sl.start <= adr < sl.stop for sl in r.sensors.values())]

    def hold(self, i: int) -> None:
        """Fix robot i's trunk where it is now (again, if it was held elsewhere)."""
        a = self.robots[i].root_qpos
        self._poses[i] = self.data.qpos[a:a + 7].copy()

    def release(self, i: int) -> None:
        """End robot i's hold, if any."""
        self._poses.pop(i, None)

    def is_held(self, i: int) -> bool:
        return i in self._poses

    def pose(self, i: int) -> np.ndarray:
        """A copy of held robot i's trunk qpos[0:7] (x, y, z, quaternion w, x, y, z)."""
        return self._poses[i].copy()

    def __bool__(self) -> bool:
        return bool(self._poses)

    def apply(self) -> None:
        """Put every held trunk back, at rest (after each physics step), and give its accelerometers
        the reading of a trunk at rest there."""
        data = self.data
        for i, pose in self._poses.items():
            a, v = self.robots[i].root_qpos, self.robots[i].root_qvel
            data.qpos[a:a + 7] = pose
            data.qvel[v:v + 6] = 0
            for adr, site in self._accels.get(i, ()):
                # The site's orientation at the step's start, which was the held pose (it was put back
                # after the step before); a reading is the site-frame specific force.
                data.sensordata[adr:adr + 3] = data.site_xmat[site].reshape(3, 3).T @ self._support


class PeriodStepper(Hook):
    """Plays brain periods on the match's data.

    `frames` holds the servo targets of the next period to play, one row per
    control tick; with `pipelined` (`match.physics_thread`) `next_frames` is
    the buffer the brains fill meanwhile, and `swap()` makes it the next.

    Args:
      model, data: the world.
      robots: the robots' handles, in the match's robot order.
      home_ctrl: the standing pose's servo targets (one robot's).
      motion_frames: control ticks per period; control_every: physics steps per control tick.
      recorder: where the trace records go.
      stopwatch: the match's stage timings.
      pipelined: frames decided in one period are played in the next.
      worker: runs the rollout beside the brains when pipelined (an `InlineWorker` runs it first).
      touches: where each period's ball touches go, one row per physics step (None: not kept).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, robots, home_ctrl: np.ndarray,
                 motion_frames: int, control_every: int, recorder: TraceRecorder, stopwatch: Stopwatch,
                 pipelined: bool = False, worker: PhysicsThread | InlineWorker | None = None,
                 touches: BallTouches | None = None):
        self.model, self.data, self.robots, self.home_ctrl = model, data, robots, home_ctrl
        self.control_every = control_every
        self.recorder, self.stopwatch, self.pipelined = recorder, stopwatch, pipelined
        self.worker = worker or InlineWorker()
        self.holds = Holds(data, robots, model)
        self._period_start: float | None = None  # Game time at the start of the period being played.
        self.step_by_step = False  # Step tick by tick (as with a hold) even with nothing held.
        self.frames = np.zeros((motion_frames, model.nu))
        self.next_frames = np.zeros_like(self.frames)
        period_steps = motion_frames * control_every
        n_state = mujoco.mj_stateSize(model, _FULL_PHYSICS)
        self._rollout = mujoco_rollout.Rollout(nthread=0)  # Steps on the calling thread.
        self._state0 = np.empty((1, n_state))
        self._warmstart0 = np.empty((1, model.nv))
        self._control = np.empty((1, period_steps, model.nu))
        self._states = np.empty((1, period_steps, n_state))
        self.touches = touches
        self._sensordata = np.empty((1, period_steps, model.nsensordata))  # Every step's, for `touches`.
        self._period_seconds = 0.0
        self._trace_data, self._trace_state = mujoco.MjData(model), mujoco.MjData(model)

    def swap(self) -> None:
        """Pipelined: the frames just decided become the next to play."""
        self.frames, self.next_frames = self.next_frames, self.frames

    def on_robot_placed(self, i: int) -> None:
        self._stand_still(i)

    def on_robot_killed(self, i: int) -> None:
        self._stand_still(i)

    def _stand_still(self, i: int) -> None:
        """Pipelined, the frames about to be played were decided before robot i was placed or
        killed: its rows become the standing pose. (Stepping in turn, the next period's frames are
        decided after the placement anyway.)"""
        if self.pipelined:
            self.frames[:, self.robots[i].ctrl] = self.home_ctrl

    def play(self, frames: np.ndarray, actions: list, concurrently: Callable[[], None] | None = None) -> None:
        """Physics through one row of `frames` per control tick, and the trace records that fall due;
        `actions` are those being played (the trace shows their roles and targets). `concurrently`,
        if given, runs meanwhile on this thread while the worker steps."""
        sw = self.stopwatch
        sw.start()
        self._period_start = float(self.data.time)  # MuJoCo's reset after a bad step zeroes data.time.
        if self.holds or self.step_by_step:
            if concurrently is not None:
                concurrently()
            self._play_held(frames, actions)
            return
        data, steps = self.data, self.control_every
        due = self._due_rows(len(frames))
        if due and due[0] == 0:  # A record at the period's first instant: the data is that state.
            self.recorder.record(data.time, actions, data, data)
            due = due[1:]
        mujoco.mj_getState(self.model, data, self._state0[0], _FULL_PHYSICS)
        t0 = data.time
        self._warmstart0[0] = data.qacc_warmstart
        self._control[0].reshape(len(frames), steps, -1)[:] = frames[:, None, :]  # Each row, `steps` times.
        sw.lap("logging")
        if concurrently is None:
            self._rollout_period()
            sw.lap("physics")
        else:
            self.worker.start(self._rollout_period)  # An InlineWorker steps the period here.
            sw.start()
            concurrently()  # Times its own stages.
            self.worker.join()
            sw.lap("physics_wait")
            sw.add("physics", self._period_seconds)
        if self.touches is not None:
            self.touches.record(t0, self._sensordata[0])
        for j in due:
            self._record_from_states(j * steps, actions)
        sw.lap("logging")

    def _due_rows(self, rows: int) -> list[int]:
        """The rows at whose start a trace record falls due (advancing the trace clock)."""
        dt = self.model.opt.timestep
        t, due = self.data.time, []  # Each row's start time, summed step by step as MuJoCo sums it.
        for j in range(rows):
            if self.recorder.due(t):
                due.append(j)
            for _ in range(self.control_every):
                t += dt
        return due

    def _rollout_period(self) -> None:
        """The prepared period in one C call. rollout clears the warning counters first and stops
        at the first new warning, which stays set for `check_stable`."""
        clock = self.stopwatch.clock
        t0 = clock()
        self._rollout.rollout([self.model], [self.data], self._state0, self._control,
                              control_spec=mujoco.mjtState.mjSTATE_CTRL, skip_checks=True,
                              nstep=self._control.shape[1], initial_warmstart=self._warmstart0,
                              state=self._states, sensordata=self._sensordata)
        self._period_seconds = clock() - t0

    def _record_from_states(self, step: int, actions: list) -> None:
        """A trace record at the instant `step` physics steps into the period, from its states.

        As when recording from the live data: qpos at that instant, and the poses from the
        kinematics of the step before (mj_step leaves the positions of its start in `xpos`)."""
        model, scratch = self.model, self._trace_data
        before = self._state0[0] if step < 2 else self._states[0, step - 2]
        mujoco.mj_setState(model, scratch, before, _FULL_PHYSICS)
        mujoco.mj_kinematics(model, scratch)
        state = self._trace_state
        mujoco.mj_setState(model, state, self._states[0, step - 1], _FULL_PHYSICS)
        self.recorder.record(state.time, actions, state, scratch)

    def _play_held(self, frames: np.ndarray, actions: list) -> None:
        """Tick by tick, with the scenario's hold after every physics step."""
        data, model, sw = self.data, self.model, self.stopwatch
        sensordata, k, t0 = self._sensordata[0], 0, data.time
        sw.start()
        for row in frames:
            if self.recorder.due(data.time):
                self.recorder.record(data.time, actions, data, data)
            sw.lap("logging")
            data.ctrl[:] = row
            for _ in range(self.control_every):
                mujoco.mj_step(model, data)
                sensordata[k] = data.sensordata  # Computed at the step's start, as the rollout's rows.
                k += 1
                self.holds.apply()
            sw.lap("physics")
        if self.touches is not None:
            self.touches.record(t0, sensordata[:k])

    def check_stable(self) -> None:
        """Raise `SimulationError` if the last period raised a MuJoCo warning or left a non-finite state."""
        data = self.data
        warned = data.warning.number  # One count per mjtWarning.
        if not warned.any() and np.isfinite(data.qpos).all():
            return
        bad = [mujoco.mjtWarning(i).name for i in np.flatnonzero(warned)]
        bad = [w for w in bad if w not in ("mjWARN_CONTACTFULL", "mjWARN_CNSTRFULL")] or bad
        start = self._period_start
        # Near the period's start: a bad step makes MuJoCo reset the state, its clock with it.
        when = f"near t={start:.3f} s" if start is not None else f"at t={data.time:.3f} s"
        raise SimulationError(
            f"unstable simulation {when}: "
            + (", ".join(bad) if bad else "non-finite state (NaN/inf in qpos)")
            + "; try a smaller physics.timestep")

    def close(self) -> None:
        """Stop the worker thread, if any."""
        self.worker.close()
