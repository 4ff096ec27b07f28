"""`[physics]`: the step, lean contacts and solver settings reach the compiled model, a match keeps its
8-ms motion frames and 32-ms brain periods at any allowed step, and a 4-ms step leaves the ball's
roll-out where the 2-ms step has it."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from arena import composer, field
from models.ers7 import constants as c
from switchsim import config
from switchsim.bench import physics as physics_bench
from switchsim.match import Match


def test_lean_contacts_prune_only_the_robots_body_geoms():
    full, lean = composer.compose(2, 1), composer.compose(2, 1, contacts="lean")
    m, n = full.model, lean.model
    robot = (m.geom_contype & ~field.WORLD_CONTYPE) != 0  # The robots' own bits (the ball has the world's).
    paws = robot & np.array([m.geom(g).name.rsplit("/", 1)[-1] in c.PAW_GEOMS.values() for g in range(m.ngeom)])
    body = robot & ~paws
    assert paws.sum() == 3 * 4 and body.sum() > 0
    assert (n.geom_condim[body] == composer.LEAN_CONDIM).all()
    np.testing.assert_array_equal(n.geom_condim[~body], m.geom_condim[~body])  # Paws, carpet, ball, goals.
    np.testing.assert_array_equal(n.geom_friction, m.geom_friction)  # No friction value changes.
    with pytest.raises(ValueError, match="'thin'"):
        composer.compose(1, 0, contacts="thin")


def test_a_body_geom_on_the_carpet_keeps_its_friction():
    """The carpet outranks the robots' shells (models/ers7/README.md, "Contact"): a fallen trunk still grips it."""
    world = composer.compose(1, 0, contacts="lean")
    model, data = world.model, mujoco.MjData(world.model)
    world.reset_to_kickoff(data)
    trunk = model.geom("blue/1/trunk").id
    data.qpos[world.indices[world.robots[0]].root_qpos + 2] = 0.05  # Trunk box (half-height 5.5 cm) in the carpet.
    mujoco.mj_forward(model, data)
    carpet = model.geom(field.CARPET_GEOM).id
    dims = [int(data.contact.dim[k]) for k in range(data.ncon)
            if {int(data.contact.geom1[k]), int(data.contact.geom2[k])} == {trunk, carpet}]
    assert dims and all(d == model.geom_condim[carpet] > composer.LEAN_CONDIM for d in dims)


def test_physics_options_reach_the_model():
    model = composer.compose(1, 0).model
    composer.set_physics_options(model, timestep=0.004, iterations=20, ls_iterations=10, tolerance=1e-6,
                                 cone="elliptic", noslip_iterations=2, jacobian="dense")
    o = model.opt
    assert (o.timestep, o.iterations, o.ls_iterations, o.tolerance, o.noslip_iterations) == (0.004, 20, 10, 1e-6, 2)
    assert o.cone == mujoco.mjtCone.mjCONE_ELLIPTIC and o.jacobian == mujoco.mjtJacobian.mjJAC_DENSE
    with pytest.raises(ValueError, match="'round'"):
        composer.set_physics_options(model, timestep=0.002, cone="round")


@pytest.mark.parametrize("timestep,steps", [(0.004, 2)])
def test_a_match_at_a_coarser_step_keeps_its_rates(timestep, steps):
    cfg = config.Config().replace(match={"perception": "global", "minutes": 0.05},
                                  physics={"timestep": timestep, "contacts": "lean"})
    m = Match(cfg)
    try:
        assert m.model.opt.timestep == timestep and m.stepper.control_every == steps
        assert m.tick_dt == pytest.approx(0.032)
        m.play(1.0)  # Walking robots; a MuJoCo warning would raise SimulationError.
        assert float(m.data.time) == pytest.approx(31 * 0.032, abs=1e-9)  # Whole brain periods.
        assert not m.data.warning.number.any()
    finally:
        m.close()


def test_the_ball_rolls_as_far_at_4_ms_as_at_2_ms():
    """The issue's check for a coarser step: the roll-out within 5 % (measured: within 0.1 %)."""
    at_2 = physics_bench.ball_rollout(1.0, config.PhysicsConfig(timestep=0.002))
    at_4 = physics_bench.ball_rollout(1.0, config.PhysicsConfig(timestep=0.004))
    assert 2.0 < at_2[0] < 3.2  # About 2.6 m from 1 m/s (arena/field.py).
    assert at_4[0] == pytest.approx(at_2[0], rel=0.05)
    assert at_4[1] == pytest.approx(at_2[1], rel=0.05)


@pytest.mark.parametrize("bench", ["gait", "physics", "speed"])
def test_the_benches_read_config_and_timestep_alike(bench, tmp_path):
    """`bench gait`, `bench physics` and `bench speed` share one reading of `--config` and
    `--timestep` (`switchsim.bench.harness`): the file's [physics], its step replaced."""
    import argparse
    import importlib

    from switchsim.bench import harness

    parser = argparse.ArgumentParser()
    importlib.import_module(f"switchsim.bench.{bench}").add_arguments(parser)
    path = tmp_path / "p.toml"
    path.write_text("[physics]\ntimestep = 0.004\ncontacts = \"lean\"\n")
    physics = harness.config_from_args(parser.parse_args(["--config", str(path), "--timestep", "0.008"])).physics
    assert (physics.timestep, physics.contacts) == (0.008, "lean")
    assert harness.physics_from_args(parser.parse_args([])) is None  # Neither: the bench's own model.
    assert harness.config_from_args(parser.parse_args([])).physics == config.PhysicsConfig()
