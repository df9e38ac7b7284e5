"""Where each inserted tine lies in its channel, compiled with numba.

This runs at the physics rate (500 Hz) whenever a tine is inside the item, for every tine: the
tine's depth along its channel, the length of it that lies inside the item's convex parts (what
the flesh's grip and bearing strength scale with, ``physics/hold.py``), and whether it has left
the item. It is plain scalar arithmetic so that numba can compile it;
``channel_geometry.py_func`` is the same code run by the Python interpreter (the tests compare
the two).

Frames: positions and axes of the channels are in the item frame; kinematics come in world.
"""

from __future__ import annotations

import numba
import numpy as np

# Result codes per tine.
KEEP = 0
RELEASED = 1  # the tine left the item (pulled out, or torn out of the flesh)

# Right after the skin gives way the tip may sit barely inside the surface (a stiff contact
# overlaps by a few hundredths of a millimetre). Puncture requires flesh ahead of the tip
# (``skewer.PIERCE_LOOKAHEAD_M``, 2 mm), so a fresh channel is not released for lying outside
# the item until the tine is this deep along it.
ENTRY_SETTLE_M = 0.002


@numba.njit(cache=True, nogil=True)
def _clip(normals: np.ndarray, offsets: np.ndarray, n_faces: np.ndarray,
          p0: np.ndarray, p1: np.ndarray) -> tuple[float, float, float]:
    """Cyrus-Beck clipping of p0 -> p1 against convex parts: (t_first, t_last, inside_fraction)."""
    dx, dy, dz = p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]
    first, last, total = 1.0, 0.0, 0.0
    for part in range(n_faces.shape[0]):
        t0, t1 = 0.0, 1.0
        out = False
        for f in range(n_faces[part]):
            nx, ny, nz = normals[part, f, 0], normals[part, f, 1], normals[part, f, 2]
            denom = nx * dx + ny * dy + nz * dz
            num = offsets[part, f] - (nx * p0[0] + ny * p0[1] + nz * p0[2])
            if denom < -1e-12:
                t = num / denom
                if t > t0:
                    t0 = t
            elif denom > 1e-12:
                t = num / denom
                if t < t1:
                    t1 = t
            elif num < 0.0:
                out = True
                break
        if not out and t1 > t0:
            if t0 < first:
                first = t0
            if t1 > last:
                last = t1
            total += t1 - t0
    return first, last, total


@numba.njit(cache=True, nogil=True)
def channel_geometry(
    inserted: np.ndarray,  # (n,) bool
    entry: np.ndarray,  # (n, 3) channel entry points, item frame
    axis: np.ndarray,  # (n, 3) channel directions, item frame
    tips_fork: np.ndarray,  # (n, 3) tine tips in the fork frame
    fork_pos: np.ndarray, R_fork: np.ndarray,  # fork body pose, world
    food_pos: np.ndarray, R_food: np.ndarray,  # item body pose, world
    normals: np.ndarray, offsets: np.ndarray, n_faces: np.ndarray,  # item convex parts
    max_depth_m: float, exit_margin_m: float,
    depth: np.ndarray,  # (n,) out: tine depth along its channel [m]
    inside: np.ndarray,  # (n,) out: length of the inserted segment inside the item [m]
    tip_inside: np.ndarray,  # (n,) out: 1 if the tip is in flesh (cutting), else 0
    status: np.ndarray,  # (n,) out: KEEP / RELEASED
) -> int:
    """Fill depth, inside length, tip state and status of every inserted tine; return how many
    are released (pulled out behind the entry, too deep, or no longer inside the item)."""
    released = 0
    w = np.empty(3)  # the fork's tine axis in the item frame
    for a in range(3):
        w[a] = R_food[0, a] * R_fork[0, 2] + R_food[1, a] * R_fork[1, 2] \
            + R_food[2, a] * R_fork[2, 2]
    tip = np.empty(3)
    start = np.empty(3)
    tw = np.empty(3)
    for t in range(inserted.shape[0]):
        status[t] = KEEP
        depth[t] = 0.0
        inside[t] = 0.0
        tip_inside[t] = 0
        if not inserted[t]:
            continue
        for a in range(3):
            tw[a] = (fork_pos[a] + R_fork[a, 0] * tips_fork[t, 0] + R_fork[a, 1] * tips_fork[t, 1]
                     + R_fork[a, 2] * tips_fork[t, 2] - food_pos[a])
        for a in range(3):
            tip[a] = R_food[0, a] * tw[0] + R_food[1, a] * tw[1] + R_food[2, a] * tw[2]
        s = ((tip[0] - entry[t, 0]) * axis[t, 0] + (tip[1] - entry[t, 1]) * axis[t, 1]
             + (tip[2] - entry[t, 2]) * axis[t, 2])
        depth[t] = s
        if s < -exit_margin_m or s > max_depth_m:
            status[t] = RELEASED
            released += 1
            continue
        if s < 0.0:
            s = 0.0
        for a in range(3):
            start[a] = tip[a] - s * w[a]
        t_first, t_last, frac = _clip(normals, offsets, n_faces, start, tip)
        inside[t] = frac * s
        tip_inside[t] = 1 if (frac > 0.0 and t_last > 1.0 - 1e-6) else 0
        if s > ENTRY_SETTLE_M and inside[t] <= 1e-4:
            status[t] = RELEASED
            released += 1
    return released
