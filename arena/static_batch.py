"""Draw the field's fixed geoms as one mesh per material: far fewer draw calls per camera frame.

On the CPU rasteriser (Mesa's llvmpipe) a head-camera frame costs about as
much per geom drawn as per pixel, and the field has ~57 fixed boxes and
cylinders (27 of them line segments). `batch_static_visuals` adds, for each
material, one mesh holding the same triangles in world coordinates, and moves
the original geoms to a hidden group, where they keep their names, their
sizes and their contacts. Cameras then draw ~6 meshes instead of ~57 geoms;
the picture is the same up to the cylinders' tessellation. Measured with
`switchsim bench speed` and `bench perception`.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

HIDDEN_GROUP = 3  # Not drawn by default (MuJoCo shows groups 0-2): the originals' new group.
BATCH_GROUP = 0  # The merged meshes' group, drawn by every camera.
CYLINDER_SEGMENTS = 16  # Facets around a merged cylinder (posts, beacons).
MESH_PREFIX = "static_"  # Merged meshes and their geoms are named static_<material>.


def batch_static_visuals(spec: mujoco.MjSpec, keep: tuple[str, ...] = ()) -> list[str]:
    """Merge the worldbody's visible boxes and cylinders into one mesh geom per material.

    Args:
      spec: a spec whose world body holds the fixed geoms (compiled here once to
        read their world poses; it stays editable).
      keep: names of geoms left as they are (the carpet plane, say).

    Returns:
      The names of the merged geoms added.
    """
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    by_material: dict[str, list[np.ndarray]] = {}
    originals = {g.name: g for g in spec.worldbody.geoms}
    for i in range(model.ngeom):
        name = model.geom(i).name
        if model.geom_bodyid[i] != 0 or model.geom_group[i] > 2 or name in keep or name not in originals:
            continue
        kind = model.geom_type[i]
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            local = _box_triangles(model.geom_size[i])
        elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
            local = _cylinder_triangles(*model.geom_size[i][:2])
        else:
            continue
        material = model.material(model.geom_matid[i]).name
        world = local @ data.geom_xmat[i].reshape(3, 3).T + data.geom_xpos[i]
        by_material.setdefault(material, []).append(world)
        originals[name].group = HIDDEN_GROUP
    added = []
    for material, triangles in by_material.items():
        tris = np.concatenate(triangles)  # (n, 3 vertices, 3)
        mesh = spec.add_mesh(name=MESH_PREFIX + material)
        mesh.uservert = tris.reshape(-1).tolist()
        mesh.userface = list(range(3 * len(tris)))
        # A visual-only mesh in the world body has no inertia of its own; the shell rule
        # accepts thin parts (the lines are 1 mm tall) that a volume rule would reject.
        mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
        spec.worldbody.add_geom(name=MESH_PREFIX + material, type=mujoco.mjtGeom.mjGEOM_MESH,
                                meshname=mesh.name, material=material, contype=0, conaffinity=0,
                                group=BATCH_GROUP)
        added.append(MESH_PREFIX + material)
    return added


def _box_triangles(half: np.ndarray) -> np.ndarray:
    """A box's 12 triangles, (12, 3, 3), counter-clockwise seen from outside, own vertices per face."""
    half = np.asarray(half, dtype=float)
    out = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            u, v = (axis + 1) % 3, (axis + 2) % 3
            if sign < 0:
                u, v = v, u  # Keep u × v pointing outward.
            corners = []
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = np.zeros(3)
                p[axis] = sign * half[axis]
                p[u] = a * half[u]
                p[v] = b * half[v]
                corners.append(p)
            out.append([corners[0], corners[1], corners[2]])
            out.append([corners[0], corners[2], corners[3]])
    return np.array(out)


def _cylinder_triangles(radius: float, half_height: float, segments: int = CYLINDER_SEGMENTS) -> np.ndarray:
    """A closed cylinder along z: side quads and two fans, (4·segments, 3, 3), outward winding."""
    out = []
    h = half_height
    top, bottom = np.array([0.0, 0.0, h]), np.array([0.0, 0.0, -h])
    for j in range(segments):
        a0, a1 = 2 * math.pi * j / segments, 2 * math.pi * (j + 1) / segments
        p0 = np.array([radius * math.cos(a0), radius * math.sin(a0), 0.0])
        p1 = np.array([radius * math.cos(a1), radius * math.sin(a1), 0.0])
        lo0, lo1, hi0, hi1 = p0 - [0, 0, h], p1 - [0, 0, h], p0 + [0, 0, h], p1 + [0, 0, h]
        out.append([lo0, lo1, hi1])
        out.append([lo0, hi1, hi0])
        out.append([top, hi0, hi1])
        out.append([bottom, lo1, lo0])
    return np.array(out)
