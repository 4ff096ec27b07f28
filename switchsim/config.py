"""Configuration: frozen dataclasses with defaults, loaded from TOML and validated.

A configuration file has one table per section; every key is optional and an
unknown one is an error (a typo must not silently fall back to a default):

    [match]
    minutes = 3.0
    seed = 0
    team_size = 4
    opponents = "none"

    [radio]
    loss = 0.1

    [physics]
    timestep = 0.004

Command-line flags override the file (`switchsim run --help`). Every value is
checked when the configuration is built; a bad one raises `ConfigError`, whose
message names the key, the value and what would be accepted.
"""

from __future__ import annotations

import dataclasses
import pathlib
import sys
import types
import typing
from typing import Any, Mapping

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

import models
from arena.dimensions import PLAYERS_PER_TEAM, Team
from coordination.config import CoordinationConfig, RadioConfig
from coordination.strategies import STRATEGY_NAMES
from controllers.walk import CONTROL_DT
from switchsim.config_checks import ConfigError, _check, _choice, _non_negative, _positive  # noqa: F401 - re-exported
from switchsim.physics_config import (CONES, CONTACTS, JACOBIANS, MAX_TIMESTEP, MIN_TIMESTEP,  # noqa: F401 - re-exported
                                      PhysicsConfig, _CONTROL_PERIOD_TOLERANCE, control_every, physics_options)

STRATEGIES = STRATEGY_NAMES  # The one list (coordination/strategies.py), under the name the CLI uses.
OPPONENTS = ("none",) + STRATEGIES
PERCEPTION_LEVELS = ("camera", "oracle", "global")
RULES = ("paper", "league")
# Bounds that keep every derived number representable: a day of game time per match (a longer
# `minutes` only overflows tick counts and wall clocks), and seeds that SQLite's signed 64-bit
# INTEGER (the experiment store) and numpy's generators both hold.
MAX_MINUTES = 24 * 60.0
MAX_SEED = 2**63 - 1
CAMERA_MODELS = ("ers7", "ideal")  # render.camera_model: the ERS-7 camera, or the render as it is.
BODY_SENSORS = ("ers7", "ideal")  # switchsim.body_sensors: the ERS-7's sensors, or exact values.
ROBOTS = models.ROBOTS  # The registered robot models (models/__init__.py), read when a value is checked.
# How a brain knows its own pose (docs/localisation.md): "auto" is "camera" under camera perception
# and "noisy" otherwise (no images to localise from).
LOCALISATION_LEVELS = ("auto", "camera", "noisy", "truth")


@dataclasses.dataclass(frozen=True)
class MatchConfig:
    """What match to play.

    Attributes:
      minutes: game time to play, in minutes.
      seed: seeds the match's one random generator: same seed, same match.
      team_size: robots in the team under study (team `blue`), goalkeeper included; 1–4.
      opponents: `none` (the paper's experiments) or the strategy of a full
        opposing team `red` of the same size.
      coordination: role allocation of team `blue`.
      perception: `camera` (rendered images → detector), `oracle` (the true
        ball when inside the camera's view cone, with noise) or `global` (a
        perfect shared ball; no images).
      rules: `paper` (ball back to the centre after a goal, penalties only
        counted) or `league` (kick-off after a goal, penalties applied).
      camera_hz: head-camera frame rate, frames per second.
      control_hz: rate of the servo targets (motion frames), per second (the
        ERS-7's motion frames run at 125 Hz).
      motion_frames: motion frames per brain decision: each robot thinks
        every `motion_frames` control ticks and sends that many frames at
        once (OPEN-R command buffers; 4 frames = 32 ms). 1 thinks every tick.
      camera_thread: render the head cameras on a worker thread while the
        physics runs (faster on two or more cores); a frame then reaches its
        brain one brain period after capture, stamped with its capture time.
        False renders synchronously, with no latency.
      physics_thread: play each brain period's motion frames one period late,
        so the physics of a period can run on a worker thread while the brains
        think about its first instant. Each robot's frames then take effect one
        brain period (32 ms) after the sensing they come from, as an OPEN-R
        robot fills its next effector buffers while the current ones play.
        Faster with `global` or `oracle` perception on two or more cores (by
        about a third on two); with `camera` on two cores about as fast, as the
        camera thread already uses the second core. The numbers do not depend
        on the thread: the same seed gives the same match. False (the default)
        thinks and steps in turn, with no latency.
      pose_noise_xy: standard deviation of each robot's own-position noise, metres.
      pose_noise_heading: standard deviation of its heading noise, radians.
      trace_hz: rate of the time series in trace.npz, per second.
      camera_model: what the head camera makes of the rendered picture (`camera` level only):
        `ers7` (the default: motion blur, colour response, vignetting and noise of the ERS-7's
        CMOS camera; docs/camera_model.md) or `ideal` (the render as it is).
      body_sensors: what a brain reads of its body (every level): `ers7` (the default: noisy
        joint encoders, attitude from a noisy low-passed accelerometer, no gyro, trunk height from
        the legs' kinematics; `switchsim.body_sensors`) or `ideal` (exact values and a gyro).
      stuck_ball_s: the referee puts a ball that has not moved 5 cm for this
        many seconds back into play, as an out ball; 0 turns the rule off.
      robot: the robot model every robot of the match is, by its name in `models.ROBOTS`
        (`ers7`, the only one so far; docs/extending.md, "Add a robot model").
      localisation: how a brain knows its own pose (docs/localisation.md): `camera` (its own
        particle filter over odometry and the beacons and goal posts it sees; camera perception
        only), `noisy` (the true pose plus `pose_noise_xy` / `pose_noise_heading` white noise), `truth`
        (the exact pose), or `auto` (the default: `camera` under camera perception, else `noisy`).
      active_vision: with camera localisation, the head glances at a landmark when the pose is
        uncertain (`controllers.head.LandmarkGlance`); false keeps it on the ball.
      trunk_motion_test: with camera localisation, the walk's odometry is left out while the
        accelerometer says the walking robot's trunk does not move (held, as in the boxes scenario:
        `controllers.trunk_motion`); false always integrates the walk's command.
      landmark_scan: with camera localisation and `active_vision`, a lost robot pans its head over
        the whole reach for landmarks instead of aiming at one (`controllers.head.LandmarkGlance`'s
        `scan`); off by default (docs/localisation.md, "The scan and held robots").
      landmark_variety_s: with camera localisation and `active_vision`, a robot whose frames over the
        last this many seconds showed landmarks in one direction only (spread less than 45°) glances at
        one that widens the spread, even when its filter is sure (`controllers.head.LandmarkGlance`'s
        `variety_s`); 0 (the default) is off (docs/localisation.md, "The second minute (session 10)").
      ball_reanchor: with camera localisation, a brain moves its own ball belief with each correction
        of its pose estimate, so the ball stays where its camera put it relative to the robot
        (`perception.ball_filter.BallFilter.reanchor`; docs/camera_model.md, "A ball near the robot").
      augmented_resetting: with camera localisation, the filter also resets when its frame evidence
        falls from its usual level (Augmented MCL, `localisation.mcl_config.MCLConfig.augmented`);
        off by default: it finds kidnapped robots sooner but gains nothing measurable in open play
        (docs/localisation.md, "Kidnap recovery (session 11)").
    """

    minutes: float = 3.0
    seed: int = 0
    team_size: int = 4
    opponents: str = "none"
    coordination: str = "switch"
    perception: str = "camera"
    rules: str = "paper"
    camera_hz: float = 30.0
    camera_thread: bool = True
    physics_thread: bool = False
    control_hz: float = 1.0 / CONTROL_DT  # 125 Hz: the motion frame rate has its home in controllers.walk.
    motion_frames: int = 4
    pose_noise_xy: float = 0.02
    pose_noise_heading: float = 0.02
    trace_hz: float = 10.0
    stuck_ball_s: float = 20.0
    camera_model: str = "ers7"
    body_sensors: str = "ers7"
    robot: str = "ers7"
    localisation: str = "auto"
    active_vision: bool = True
    trunk_motion_test: bool = True
    landmark_scan: bool = False
    ball_reanchor: bool = True
    landmark_variety_s: float = 0.0
    augmented_resetting: bool = False

    def __post_init__(self):
        _positive("match.minutes", self.minutes)
        _check(self.minutes <= MAX_MINUTES, f"match.minutes={self.minutes!r} must be at most {MAX_MINUTES:g}")
        _check(isinstance(self.seed, int) and not isinstance(self.seed, bool) and 0 <= self.seed <= MAX_SEED,
               f"match.seed={self.seed!r} must be an integer from 0 to 2**63-1 ({MAX_SEED})")
        _check(isinstance(self.team_size, int) and 1 <= self.team_size <= PLAYERS_PER_TEAM,
               f"match.team_size={self.team_size!r} must be an integer from 1 to {PLAYERS_PER_TEAM}")
        _choice("match.opponents", self.opponents, OPPONENTS)
        _choice("match.coordination", self.coordination, STRATEGIES)
        _choice("match.perception", self.perception, PERCEPTION_LEVELS)
        _choice("match.rules", self.rules, RULES)
        _positive("match.control_hz", self.control_hz)
        _check(isinstance(self.motion_frames, int) and 1 <= self.motion_frames <= 16,
               f"match.motion_frames={self.motion_frames!r} must be an integer from 1 to 16")
        _check(isinstance(self.camera_thread, bool),
               f"match.camera_thread={self.camera_thread!r} must be true or false")
        _check(isinstance(self.physics_thread, bool),
               f"match.physics_thread={self.physics_thread!r} must be true or false")
        _positive("match.camera_hz", self.camera_hz)
        _check(self.camera_hz <= self.control_hz,
               f"match.camera_hz={self.camera_hz!r} exceeds match.control_hz={self.control_hz!r}")
        _non_negative("match.pose_noise_xy", self.pose_noise_xy)
        _non_negative("match.pose_noise_heading", self.pose_noise_heading)
        _positive("match.trace_hz", self.trace_hz)
        _non_negative("match.stuck_ball_s", self.stuck_ball_s)
        _choice("match.camera_model", self.camera_model, CAMERA_MODELS)
        _choice("match.body_sensors", self.body_sensors, BODY_SENSORS)
        _choice("match.robot", self.robot, tuple(ROBOTS))
        _choice("match.localisation", self.localisation, LOCALISATION_LEVELS)
        _check(not (self.localisation == "camera" and self.perception != "camera"),
               f"match.localisation='camera' needs match.perception='camera' (images to localise from), "
               f"got perception={self.perception!r}")
        _check(isinstance(self.active_vision, bool),
               f"match.active_vision={self.active_vision!r} must be true or false")
        _check(isinstance(self.trunk_motion_test, bool),
               f"match.trunk_motion_test={self.trunk_motion_test!r} must be true or false")
        _check(isinstance(self.landmark_scan, bool),
               f"match.landmark_scan={self.landmark_scan!r} must be true or false")
        _check(isinstance(self.ball_reanchor, bool),
               f"match.ball_reanchor={self.ball_reanchor!r} must be true or false")
        _check(isinstance(self.augmented_resetting, bool),
               f"match.augmented_resetting={self.augmented_resetting!r} must be true or false")
        _non_negative("match.landmark_variety_s", self.landmark_variety_s)

    @property
    def localisation_level(self) -> str:
        """`localisation` with `auto` resolved: camera, noisy or truth."""
        if self.localisation != "auto":
            return self.localisation
        return "camera" if self.perception == "camera" else "noisy"

    @property
    def duration_s(self) -> float:
        return self.minutes * 60.0

    @property
    def teams(self) -> tuple[Team, ...]:
        """The teams on the field: blue, and red when there are opponents."""
        return tuple(Team) if self.opponents != "none" else (Team.BLUE,)

    @property
    def team_sizes(self) -> dict[Team, int]:
        """Robots of each team (0 for red without opponents), goalkeeper included."""
        return {team: self.team_size if team in self.teams else 0 for team in Team}


@dataclasses.dataclass(frozen=True)
class Config:
    """A whole run: the match, the radio, the coordination of each team, and the physics."""

    match: MatchConfig = MatchConfig()
    radio: RadioConfig = RadioConfig()
    coordination: CoordinationConfig = CoordinationConfig()
    physics: PhysicsConfig = PhysicsConfig()

    def __post_init__(self):
        mc, dt = self.match, self.physics.timestep
        steps = 1.0 / (mc.control_hz * dt)
        _check(steps >= 1.0 - _CONTROL_PERIOD_TOLERANCE,
               f"match.control_hz={mc.control_hz!r} exceeds the physics rate 1/physics.timestep={1 / dt:g}")
        _check(abs(steps - round(steps)) <= _CONTROL_PERIOD_TOLERANCE * steps,
               f"physics.timestep={dt!r} s does not divide the control period 1/match.control_hz="
               f"{1000 / mc.control_hz:g} ms into whole steps (with control_hz = 125: 0.002, 0.004 or 0.008)")
        period = self.brain_dt
        _check(mc.duration_s >= period - 1e-12,
               f"match.minutes={mc.minutes!r} is shorter than one brain period ({period:g} s): nothing would be played")

    @property
    def control_every(self) -> int:
        """Physics steps per control tick (4 at 125 Hz on a 2-ms step)."""
        return control_every(self.match.control_hz, self.physics.timestep)

    @property
    def control_dt(self) -> float:
        """Seconds per control tick (motion frame)."""
        return self.control_every * self.physics.timestep

    @property
    def brain_dt(self) -> float:
        """Seconds per brain period: `motion_frames` control ticks."""
        return self.match.motion_frames * self.control_dt

    def replace(self, **sections: Mapping[str, Any]) -> "Config":
        """A copy with some keys of some sections changed, validated: `cfg.replace(match={"seed": 3})`."""
        changes = {}
        for section, values in sections.items():
            _check(section in _SECTIONS, f"unknown section [{section}]; sections are {', '.join(_SECTIONS)}")
            _check(section != "match" or "physics_dt" not in values,
                   "match.physics_dt has moved: set the physics step as [physics] timestep (seconds)")
            current = getattr(self, section)
            changes[section] = _build(type(current), {**_as_dict(current), **dict(values)}, section)
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, dict[str, Any]]:
        return {name: _as_dict(getattr(self, name)) for name in _SECTIONS}


_SECTIONS = tuple(f.name for f in dataclasses.fields(Config))


def _as_dict(section) -> dict[str, Any]:
    return {f.name: getattr(section, f.name) for f in dataclasses.fields(section)}


def _coerce(key: str, value: Any, annotation: Any) -> Any:
    """Check a TOML value against a field's type; ints are accepted where floats are expected."""
    if isinstance(annotation, str):  # `from __future__ import annotations`
        annotation = {"float": float, "int": int, "str": str, "bool": bool}.get(annotation, annotation)
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType):
        options = typing.get_args(annotation)
        for option in options:
            try:
                return _coerce(key, value, option)
            except ConfigError:
                pass
        raise ConfigError(f"{key}={value!r} has the wrong type")
    if annotation is type(None):
        _check(value is None, f"{key}={value!r} must be empty")
        return value
    if annotation is bool:
        _check(isinstance(value, bool), f"{key}={value!r} must be true or false")
        return value
    if annotation is int:
        _check(isinstance(value, int) and not isinstance(value, bool), f"{key}={value!r} must be an integer")
        return value
    if annotation is float:
        _check(isinstance(value, (int, float)) and not isinstance(value, bool), f"{key}={value!r} must be a number")
        return float(value)
    if annotation is str:
        _check(isinstance(value, str), f"{key}={value!r} must be a string")
        return value
    return value  # Other types (tuples…) are left to the dataclass's own validation.


def _build(cls, values: Mapping[str, Any], section: str):
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(values) - set(fields))
    _check(not unknown, f"unknown key(s) in [{section}]: {', '.join(unknown)}; "
           f"known keys are {', '.join(fields)}")
    hints = typing.get_type_hints(cls)
    kwargs = {k: _coerce(f"{section}.{k}", v, hints.get(k, fields[k].type)) for k, v in values.items()}
    try:
        return cls(**kwargs)
    except ConfigError:
        raise
    except (ValueError, TypeError) as e:
        raise ConfigError(f"[{section}]: {e}") from None


def from_dict(values: Mapping[str, Any]) -> Config:
    """A `Config` from nested dictionaries (as TOML parses them), validated."""
    unknown = sorted(set(values) - set(_SECTIONS))
    _check(not unknown, f"unknown section(s): {', '.join(f'[{u}]' for u in unknown)}; "
           f"sections are {', '.join(f'[{s}]' for s in _SECTIONS)}")
    for name in _SECTIONS:
        table = values.get(name, {})
        _check(isinstance(table, Mapping), f"[{name}] must be a table, got {table!r}")
    _check("physics_dt" not in values.get("match", {}),
           "match.physics_dt has moved: set the physics step as [physics] timestep (seconds)")
    _check("strategy" not in values.get("coordination", {}),
           "[coordination] strategy is not set here: each team's strategy is match.coordination "
           "(team blue) and match.opponents (team red)")
    sections = {}
    for name in _SECTIONS:
        table = values.get(name, {})
        sections[name] = _build(type(getattr(Config(), name)), table, name)
    return Config(**sections)


def read_toml(path: pathlib.Path, what: str = "configuration", error: type[ConfigError] = ConfigError) -> dict:
    """Parse a TOML file; an unreadable or malformed one raises `error` naming the file."""
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise error(f"cannot read {what} file {str(path)!r}: {e.strerror or e}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        line = raw[:e.start].count(b"\n") + 1
        raise error(f"{what} file {str(path)!r} is not UTF-8 text (byte {raw[e.start]:#04x} on line {line}); "
                    "TOML files are UTF-8") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise error(f"{what} file {str(path)!r} is not valid TOML: {e}") from None
    except RecursionError:  # tomllib parses nested arrays and tables recursively.
        raise error(f"{what} file {str(path)!r} nests arrays or tables too deeply to read") from None


def load(path: str | pathlib.Path) -> Config:
    """Read and validate a TOML configuration file."""
    path = pathlib.Path(path)
    values = read_toml(path)
    try:
        return from_dict(values)
    except ConfigError as e:
        raise ConfigError(f"{path}: {e}") from None
