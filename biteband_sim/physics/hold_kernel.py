"""What the flesh around the inserted tines carries, and how much of the weld's load it keeps,
compiled with numba.

This runs at the physics rate (500 Hz) whenever a tine is inside the item: the caps that the
weld of ``physics/hold.py`` yields at, summed over the inserted tines; the weld's moment about
the middle of the channels; the Coulomb friction that the lateral load and the bearing couple
add along the tines; and the share of the elastic offset the flesh keeps across and along the
tines (below 1 where a load exceeds its cap). The model is documented in ``docs/physics.md``
("Inside: the weld and what the flesh carries"); the skewer model (``physics/skewer.py``)
applies the result.

It is plain scalar arithmetic, in the order the interpreted version used, so that numba's
results are the interpreter's to the bit; ``hold_load.py_func`` (with its helpers'
``py_func``) is the same code run by the interpreter (the tests compare the two). Matrix products stay with the caller, in numpy,
whose BLAS rounds differently from scalar code.
"""

from __future__ import annotations

import numba
import numpy as np

# Layout of ``hold_load``'s output vector.
TORQUE = slice(0, 3)  # the weld's moment about the channels, fork frame [N m]
TORQUE_CAPS = slice(3, 6)  # what the flesh carries about x, y, z before the tines turn [N m]
KEEP_ACROSS = 6  # share of the elastic offset kept across the tines (< 1: the flesh tears)
KEEP_ALONG = 7  # ... and along them (< 1: the tines slide)
TEARS = 8  # 1 where the load across the tines exceeds what the flesh carries, else 0
# The loads the caps were compared with, and the caps (stored for recordings; nothing reads them
# back in the physics).
LATERAL = 9  # the weld's load across the tines (hypot of its fork x and y force) [N]
LATERAL_CAP = 10  # what the flesh carries across the tines before it tears [N]
AXIAL = 11  # the weld's load along the tines (its fork z force) [N]
AXIAL_CAP = 12  # what the flesh carries along the tines before they slide [N]
N_OUT = 13


@numba.njit(cache=True, nogil=True)
def _first_min(a: float, b: float) -> float:
    """``min(a, b)`` as Python computes it (the first argument unless the second is smaller)."""
    return b if b < a else a


@numba.njit(cache=True, nogil=True)
def _first_max(a: float, b: float) -> float:
    """``max(a, b)`` as Python computes it."""
    return b if b > a else a


@numba.njit(cache=True, nogil=True)
def _channels_middle(
    inserted: np.ndarray, inside_m: np.ndarray, depth_m: np.ndarray, tips_fork: np.ndarray,
) -> tuple[int, float, float, float, float, float]:
    """Over the inserted tines: their count, mean tip x (the row's centre), mean inserted
    length, and the sums of x, y and z of the channels' middles (fork frame) [m]."""
    n = 0
    centre = 0.0
    mean_inside = 0.0
    mx = my = mz = 0.0
    for t in range(inserted.shape[0]):
        if inserted[t]:
            n += 1
            centre += tips_fork[t, 0]
            mean_inside += inside_m[t]
            mx += tips_fork[t, 0]
            my += tips_fork[t, 1]
            # The middle of the inserted part of the channel, 0.5 * inside behind the entry.
            mz += tips_fork[t, 2] - (depth_m[t] - 0.5 * inside_m[t])
    centre = centre / n
    mean_inside = mean_inside / n
    return n, centre, mean_inside, mx, my, mz


@numba.njit(cache=True, nogil=True)
def _flesh_caps(
    inserted: np.ndarray, inside_m: np.ndarray, tip_in: np.ndarray, tips_fork: np.ndarray,
    centre: float, grip_per_m: float, ring_n: float, tear_n_per_m: float, skin_tear_n: float,
    scale: float,
) -> tuple[float, float, float, float, float, int]:
    """Summed over the inserted tines: the lateral (bearing) cap [N], the grip [N], the
    bending, tilt and spin caps [N m], and the number of tips cutting flesh."""
    lateral_cap = grip_total = bend = tilt_y = spin = 0.0
    tips_cutting = 0
    for t in range(inserted.shape[0]):
        if inserted[t]:
            length = inside_m[t]
            bearing = (tear_n_per_m * length + skin_tear_n) * scale
            grip = grip_per_m * length + ring_n
            lever = abs(tips_fork[t, 0] - centre)  # along the row (x)
            lateral_cap += bearing
            grip_total += grip
            bend += bearing * length / 4.0  # bearing load along a pin turning in flesh
            tilt_y += grip * lever
            spin += bearing * lever
            tips_cutting += tip_in[t]
    return lateral_cap, grip_total, bend, tilt_y, spin, tips_cutting


@numba.njit(cache=True, nogil=True)
def hold_load(
    inserted: np.ndarray,  # (n,) bool
    inside_m: np.ndarray,  # (n,) inserted length inside the item [m]
    depth_m: np.ndarray,  # (n,) tine depth along its channel [m]
    tip_in: np.ndarray,  # (n,) int: 1 where the tip is in flesh (it cuts)
    tips_fork: np.ndarray,  # (n, 3) tine tips, fork frame [m]
    origin_fork: np.ndarray,  # (3,) the item's body origin, fork frame [m]
    force: np.ndarray,  # (3,) the weld's force on the item, fork frame [N]
    torque_origin: np.ndarray,  # (3,) its torque about the item's origin, fork frame [N m]
    lateral_n: float,  # |force| across the tines (hypot of x and y) [N]
    grip_per_m: float,  # the flesh's grip on a shank, slot and split included [N/m]
    ring_n: float,  # a punctured skin's clamp on each shank [N]
    tear_n_per_m: float,  # bearing strength across a tine [N/m]
    skin_tear_n: float,  # the skin's tear strength [N]
    scale: float,  # what is left of the hold (1, or the residual after a split)
    cutting_n: float,  # force to drive a tip deeper through flesh [N]
    friction: float,  # Coulomb coefficient of flesh on steel
    min_lever_m: float,  # shortest inserted length the bearing couple is taken over [m]
    couple_factor: float,  # bearing couple: pressing force = factor * M / L
    out: np.ndarray,  # (N_OUT,) out
) -> None:
    """Fill ``out`` (layout above) for the inserted tines (at least one)."""
    n, centre, mean_inside, mx, my, mz = _channels_middle(inserted, inside_m, depth_m, tips_fork)
    lateral_cap, grip_total, bend, tilt_y, spin, tips_cutting = _flesh_caps(
        inserted, inside_m, tip_in, tips_fork, centre, grip_per_m, ring_n, tear_n_per_m,
        skin_tear_n, scale)
    axial_in = grip_total + cutting_n * tips_cutting
    # The moment about the middle of the channels: the weld's torque plus the lever of its force
    # from there to the item's origin, where the weld acts. The flesh around the tines carries
    # it, so an item pierced off its centre of mass pries at the tines with its weight's lever.
    lx, ly, lz = origin_fork[0] - mx / n, origin_fork[1] - my / n, origin_fork[2] - mz / n
    fx, fy, fz = force[0], force[1], force[2]
    tx = torque_origin[0] + (ly * fz - lz * fy)
    ty = torque_origin[1] + (lz * fx - lx * fz)
    tz = torque_origin[2] + (lx * fy - ly * fx)
    # The flesh presses on the tines with the lateral load and with the bearing couple that
    # carries the moment about the row (pins turning in flesh): both add Coulomb friction
    # along the tines.
    couple = couple_factor * _first_min(abs(tx), bend) / _first_max(mean_inside, min_lever_m)
    axial = fz
    cap_axial = (axial_in if axial > 0.0 else grip_total) \
        + friction * (_first_min(lateral_n, lateral_cap) + couple)
    keep_across = keep_along = 1.0
    tears = 0.0
    if lateral_n > lateral_cap:
        keep_across = lateral_cap / lateral_n  # tearing across the tines
        tears = 1.0
    if abs(axial) > cap_axial:
        keep_along = cap_axial / abs(axial)  # sliding along them
    out[0], out[1], out[2] = tx, ty, tz
    out[3], out[4], out[5] = bend, bend + tilt_y, spin
    out[KEEP_ACROSS] = keep_across
    out[KEEP_ALONG] = keep_along
    out[TEARS] = tears
    out[LATERAL] = lateral_n
    out[LATERAL_CAP] = lateral_cap
    out[AXIAL] = axial
    out[AXIAL_CAP] = cap_axial
