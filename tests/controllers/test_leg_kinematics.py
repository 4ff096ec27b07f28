"""Forward/inverse kinematics of the legs: round trips, MuJoCo agreement, limits."""

import mujoco
import numpy as np
from hypothesis import given, settings, strategies as st

from controllers import leg_kinematics as lk
from models.ers7 import constants as c


def _random_angles(rng, n):
    q = rng.uniform(lk.JOINT_LOWER, lk.JOINT_UPPER, size=(n, 4, 3))
    q[..., 2] = np.abs(q[..., 2])  # The IK's branch: knee flexed (q3 >= 0).
    return q


def test_ik_fk_round_trip_over_the_workspace():
    q = _random_angles(np.random.default_rng(0), 5000)
    p = lk.forward(q)
    ik = lk.inverse(p)
    assert ik.reachable.all()
    np.testing.assert_allclose(lk.forward(ik.q), p, atol=1e-9)
    np.testing.assert_allclose(ik.q, q, atol=1e-7)


@settings(max_examples=200, deadline=None)
@given(st.floats(-0.06, 0.06), st.floats(-0.005, 0.04), st.floats(0.08, 0.11))
def test_ik_reaches_the_walking_workspace(dx, dy, depth):
    """Boxes around each hip that the trot uses: every point is reached exactly."""
    p = lk.HIPS + np.array([dx, 0.0, -depth])
    p[:, 1] += dy * lk.SIDE_SIGN  # dy > 0: outward for every leg.
    ik = lk.inverse(p)
    assert ik.reachable.all()
    np.testing.assert_allclose(lk.forward(ik.q), p, atol=1e-9)


def test_unreachable_targets_are_flagged_and_clipped_to_the_limits():
    p = lk.HIPS + np.array([0.0, 0.0, -0.5])  # Far beyond the leg's span.
    ik = lk.inverse(p)
    assert not ik.reachable.any()
    assert np.all(ik.q >= lk.JOINT_LOWER - 1e-12) and np.all(ik.q <= lk.JOINT_UPPER + 1e-12)
    inward = lk.HIPS + np.array([0.0, 0.0, -0.1]) - np.array([0, 0.09, 0]) * lk.SIDE_SIGN[:, None]
    ik = lk.inverse(inward)  # Needs abduction beyond -10°.
    assert not ik.reachable.any()


def test_sign_conventions():
    zero = np.zeros((4, 3))
    fwd = zero.copy(); fwd[:, 0] = 0.3
    assert np.all(lk.forward(fwd)[:, 0] > lk.forward(zero)[:, 0])  # Rotator positive: paw forward.
    out = zero.copy(); out[:, 1] = 0.3
    assert np.all((lk.forward(out)[:, 1] - lk.HIPS[:, 1]) * lk.SIDE_SIGN > 0)  # Abductor positive: outward.
    knee = zero.copy(); knee[:, 2] = 0.5
    dx = lk.forward(knee)[:, 0] - lk.forward(zero)[:, 0]
    assert np.all(dx[:2] > 0) and np.all(dx[2:] < 0)  # Front paws swing forward, hind backward.


def test_fk_agrees_with_the_mujoco_model():
    m = mujoco.MjModel.from_xml_path(str(c.SCENE_XML))
    d = mujoco.MjData(m)
    adr = [m.jnt_qposadr[m.joint(j).id] for leg in c.LEGS for j in c.LEG_JOINTS[leg]]
    root = m.jnt_qposadr[m.joint(c.FREE_JOINT).id]
    for q in _random_angles(np.random.default_rng(1), 20):
        d.qpos[:] = 0
        d.qpos[root + 3] = 1.0
        d.qpos[adr] = q.ravel()
        mujoco.mj_kinematics(m, d)
        trunk = d.body(c.ROOT_BODY).xpos
        sites = np.array([d.site(c.PAW_SITES[leg]).xpos for leg in c.LEGS]) - trunk
        np.testing.assert_allclose(sites, lk.forward(q), atol=1e-12)


def test_shapes_broadcast():
    q = np.zeros((2, 5, 4, 3))
    assert lk.forward(q).shape == (2, 5, 4, 3)
    assert lk.inverse(lk.forward(q)).reachable.shape == (2, 5, 4)
    np.testing.assert_array_equal(lk.ctrl_to_leg_angles(lk.leg_angles_to_ctrl(q)), q)
