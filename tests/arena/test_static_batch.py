"""The field's fixed geoms are drawn as one mesh per material; the originals keep names and contacts."""

import mujoco
import numpy as np

from arena import composer, static_batch
from arena.field import CARPET_GEOM


def test_cameras_draw_few_fixed_geoms_and_the_originals_still_collide():
    world = composer.compose(blue=1, red=0)
    m = world.model
    fixed = [i for i in range(m.ngeom) if m.geom_bodyid[i] == 0]
    drawn = [i for i in fixed if m.geom_group[i] <= 2]
    names = {m.geom(i).name for i in drawn}
    assert CARPET_GEOM in names
    assert {"static_line", "static_wall", "static_goal_sky_blue", "static_goal_yellow"} <= names
    assert len(drawn) <= 8 < len(fixed) - len(drawn)
    # Walls, goals and beacons still collide; the merged meshes never do.
    wall = m.geom("wall_left").id
    assert m.geom_group[wall] == static_batch.HIDDEN_GROUP and m.geom_contype[wall] == 1
    for name in names - {CARPET_GEOM}:
        g = m.geom(name).id
        assert m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0


def test_merged_lines_cover_the_same_ground_as_the_line_boxes():
    world = composer.compose(blue=1, red=0)
    m = world.model
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    mesh = m.mesh("static_line").id
    start, count = m.mesh_vertadr[mesh], m.mesh_vertnum[mesh]
    # Mesh vertices are stored relative to the mesh frame: bring them to the world.
    g = m.geom("static_line").id
    verts = m.mesh_vert[start:start + count] @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]
    lines = [i for i in range(m.ngeom) if m.geom(i).name.startswith("line_")]
    lo = np.min([d.geom_xpos[i] - m.geom_rbound[i] for i in lines], axis=0)
    hi = np.max([d.geom_xpos[i] + m.geom_rbound[i] for i in lines], axis=0)
    side = m.geom("line_side_left").id
    np.testing.assert_allclose(verts[:, 1].max(), d.geom_xpos[side, 1] + m.geom_size[side, 1], atol=1e-6)
    assert np.all(verts[:, :2] >= lo[:2] - 1e-6) and np.all(verts[:, :2] <= hi[:2] + 1e-6)
