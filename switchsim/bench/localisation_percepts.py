"""Landmark percepts against the truth: how often the detector misreads, for `bench localisation`.

The bench knows what the brain must not: each robot's true pose when a frame
was taken. Every percept a brain's landmark detector reports
(`controllers.localiser.SelfLocaliser.last_percepts`) is compared with the
bearing and distance of the landmark it names, seen from the robot's true pose
at the frame's capture (robot frame: on the ground below the trunk centre,
heading the trunk's). A percept's error is the detector's and the head's
kinematics' together (joint readings, trunk height and tilt), as the filter
receives it.

Printed per landmark kind (beacons, goal posts): the count, the share whose
bearing is off by more than `MISREAD_DEG` (a misread: the wrong landmark, or
something else taken for one) and how many of those point nearer to a beacon
than to any post, and the median distance error ratio (measured / true − 1) of
the ranged percepts that are not misreads, by true distance band.
"""

from __future__ import annotations

import math

import numpy as np

from perception.landmark_map import landmark_map

MISREAD_DEG = 20.0  # Degrees: a bearing off by more is a misread (the filter's bearing sigma is 2-5 degrees).
RANGE_BANDS = ((0.0, 1.0), (1.0, 2.0), (2.0, math.inf))  # Metres, of the true distance.
KINDS = ("beacon", "goal")  # Percept names begin with their kind: beacon_..., goal_..._post_...


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class PerceptCheck:
    """Collects each new frame's landmark percepts beside the truth during a match.

    Call `tick(match)` once a brain period before the match's own tick (the bench's `on_tick`):
    it keeps the true poses of this instant (when a frame taken now is captured) and checks the
    percepts of every frame a brain searched since the last call. `rows` holds one row per percept:
    (kind index, bearing error rad, true distance m, measured distance m or nan, nearest landmark
    is a beacon (0/1)).
    """

    KEEP_TICKS = 8  # True poses kept: a frame reaches its brain one brain period after capture.

    def __init__(self, dims=None):
        lmap = landmark_map() if dims is None else landmark_map(dims)
        self._where = {lm.name: (lm.x, lm.y) for lm in lmap.all()}
        self._beacons = {lm.name for lm in lmap.beacons}
        self._poses: dict[float, list] = {}
        self._seen_frames: dict[int, float] = {}
        self.rows: list[tuple[int, float, float, float, int]] = []

    def tick(self, match) -> None:
        t = round(float(match.data.time), 9)
        self._poses[t] = [match.sensors.true_pose(match.data, i) for i in range(len(match.robots))]
        while len(self._poses) > self.KEEP_TICKS:
            del self._poses[next(iter(self._poses))]
        for i, brain in enumerate(match.brains):
            localiser = getattr(brain, "localiser", None)
            if localiser is None or localiser.last_frame_t is None:
                continue
            frame_t = round(float(localiser.last_frame_t), 9)
            if self._seen_frames.get(i) == frame_t:
                continue
            self._seen_frames[i] = frame_t
            poses = self._poses.get(frame_t)
            if poses is not None and poses[i] is not None:
                self.add(poses[i], localiser.last_percepts)

    def moved(self, i: int) -> None:
        """Robot i was just put elsewhere by hand: the frame taken this tick is not checked (its true
        pose is known only after the physics' next forward pass)."""
        if self._poses:
            poses = self._poses[next(reversed(self._poses))]
            poses[i] = None

    def add(self, pose: tuple[float, float, float], percepts) -> None:
        """Check `percepts` of one frame taken from the true world pose `pose` (x, y, heading)."""
        x, y, heading = pose
        for p in percepts:
            kind = p.name.split("_", 1)[0]
            if kind not in KINDS:
                continue
            lx, ly = self._where[p.name]
            bearing = _wrap(math.atan2(ly - y, lx - x) - heading)
            error = _wrap(p.bearing - bearing)
            nearest = min(self._where, key=lambda n: abs(_wrap(p.bearing + heading - math.atan2(
                self._where[n][1] - y, self._where[n][0] - x))))
            self.rows.append((KINDS.index(kind), error, math.hypot(lx - x, ly - y),
                              math.nan if p.distance is None else float(p.distance), int(nearest in self._beacons)))

    def array(self) -> np.ndarray:
        return np.array(self.rows, dtype=float).reshape(-1, 5)


def summary(rows: np.ndarray) -> dict:
    """Per kind: count, misreads (share, pointing at a beacon), ranged percepts' median distance error
    ratio by true-distance band (count, median) of the percepts that are not misreads."""
    out = {}
    for k, kind in enumerate(KINDS):
        r = rows[rows[:, 0] == k]
        misread = np.degrees(np.abs(r[:, 1])) > MISREAD_DEG
        bands = []
        for lo, hi in RANGE_BANDS:
            sel = (~misread) & np.isfinite(r[:, 3]) & (r[:, 2] >= lo) & (r[:, 2] < hi)
            ratio = r[sel, 3] / r[sel, 2] - 1.0
            bands.append((int(sel.sum()), float(np.median(ratio)) if sel.any() else math.nan))
        out[kind] = {"n": len(r), "misread": int(misread.sum()),
                     "misread_share": float(misread.mean()) if len(r) else math.nan,
                     "misread_at_beacon": int((misread & (r[:, 4] > 0)).sum()), "bands": bands,
                     "bearing_p90_deg": float(np.percentile(np.degrees(np.abs(r[:, 1])), 90)) if len(r) else math.nan}
    return out


def lines(rows: np.ndarray) -> list[str]:
    """The bench's printed section (see the module docstring)."""
    s = summary(rows)
    band_names = [f"{lo:g}-{hi:g} m" if math.isfinite(hi) else f">{lo:g} m" for lo, hi in RANGE_BANDS]
    out = [f"  landmark percepts against the truth (bearing off > {MISREAD_DEG:g}° = misread; distance "
           f"measured/true - 1, median, by true distance):"]
    for kind in KINDS:
        k = s[kind]
        if not k["n"]:
            out.append(f"    {kind + 's':<8} none seen")
            continue
        bands = ", ".join(f"{name} {m:+.1%} (n {n})" if n else f"{name} - (n 0)"
                          for name, (n, m) in zip(band_names, k["bands"]))
        out.append(f"    {kind + 's' if kind == 'beacon' else 'posts':<8} {k['n']} seen, misread {k['misread']} "
                   f"({k['misread_share']:.1%}; {k['misread_at_beacon']} at a beacon), bearing p90 "
                   f"{k['bearing_p90_deg']:.1f}°; distance {bands}")
    return out
