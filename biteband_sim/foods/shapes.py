"""Bite-sized shapes of the 18 foods, as cut for feeding, built in a nominal resting pose.

Each function draws its shape parameters (sizes in [m], curvature, lobes) from ``rng`` and
returns a closed trimesh mesh with z roughly up in the pose it rests in on a plate;
``geometry.to_item_frame`` then fixes the exact frame. Ranges are typical kitchen cuts for
assisted feeding (one bite: every piece fits a 4 x 4 x 7 cm box).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from biteband_sim._lazy import lazy_import

trimesh = lazy_import("trimesh")

from biteband_sim.foods import geometry as g


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def apple_slice(rng: np.random.Generator) -> trimesh.Trimesh:
    """A cored wedge lying on a cut face: ~6 x 2 x 1.5 cm, skin arc on one long side."""
    length, width, height = _u(rng, 0.056, 0.064), _u(rng, 0.018, 0.022), _u(rng, 0.0135, 0.0165)
    xs = np.linspace(-0.5, 0.5, 7)
    taper = 0.5 + 0.5 * np.sqrt(np.clip(1.0 - (2.0 * xs) ** 2, 0.0, 1.0))  # apple outline
    # Cross-section in (y, z), unit box: flat cut face at z = 0, the sloped core cut on -y,
    # the skin arc on +y. The section shrinks towards the ends (bottom face stays flat).
    arc = np.linspace(0.0, 0.5 * np.pi, 4)
    prof = [(-0.5, 0.0), (-0.5, 0.55)] + [(-0.1 + 0.6 * np.cos(a), np.sin(a)) for a in arc]
    pts = [[x * length, py * width * t, pz * height * t] for x, t in zip(xs, taper) for py, pz in prof]
    return g.hull(np.array(pts))


def banana_coin(rng: np.random.Generator) -> trimesh.Trimesh:
    """A round slice 3.0-3.6 cm across, 1.0-1.5 cm thick, slightly oval, edges rounded."""
    d, t = _u(rng, 0.030, 0.036), _u(rng, 0.010, 0.015)
    ovality = _u(rng, 1.0, 1.12)
    phi = np.linspace(0.0, 2.0 * np.pi, 14, endpoint=False)
    ring = np.stack([0.5 * d * ovality * np.cos(phi), 0.5 * d * np.sin(phi)], 1)
    pts = [np.column_stack([ring * s, np.full(len(phi), z)]) for s, z in ((0.94, -0.5 * t), (1.0, -0.3 * t), (1.0, 0.3 * t), (0.94, 0.5 * t))]
    return g.hull(np.concatenate(pts))


def _shell(length: float, radius: float, wall: float, arc_rad: float, nu: int, nv: int) -> trimesh.Trimesh:
    """A cylindrical shell strip along x, convex side up (an arch resting on its cut edges)."""
    def mid(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        th = (v - 0.5) * arc_rad
        return np.stack([(u - 0.5) * length, radius * np.sin(th), radius * np.cos(th) - radius], -1)

    def normal(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        th = (v - 0.5) * arc_rad
        return np.stack([0.0 * u, np.sin(th), np.cos(th)], -1)

    return g.thick_sheet(mid, normal, wall, nu, nv)


def pepper_strip(rng: np.random.Generator) -> trimesh.Trimesh:
    """A strip of pepper wall 5-6 cm x 1.6-2.2 cm, 5-7 mm thick, curved with the fruit
    (radius 3-4.5 cm), skin side up."""
    length, radius, wall = _u(rng, 0.050, 0.060), _u(rng, 0.030, 0.045), _u(rng, 0.005, 0.007)
    width = _u(rng, 0.016, 0.022)
    return _shell(length, radius, wall, width / radius, 3, 6)


def celery_stick(rng: np.random.Generator) -> trimesh.Trimesh:
    """A petiole stick 5-6.5 cm long with its C-shaped section (1.5-2 cm wide, wall 4-6 mm),
    lying on the tips of the C, back up."""
    length, width, wall = _u(rng, 0.050, 0.065), _u(rng, 0.015, 0.020), _u(rng, 0.004, 0.006)
    arc = _u(rng, 2.2, 2.8)  # rad of the C
    radius = 0.5 * width / np.sin(0.5 * arc)
    return _shell(length, radius, wall, arc, 3, 7)


def _floret(rng: np.random.Generator, crown_d: tuple[float, float], length: tuple[float, float],
            stalk_d: tuple[float, float], dome: float) -> trimesh.Trimesh:
    """A floret: stalk widening into a lobed crown, axis along x (lying on its side)."""
    cd, ln, sd = _u(rng, *crown_d), _u(rng, *length), _u(rng, *stalk_d)
    crown_start = _u(rng, 0.35, 0.5) * ln
    x = np.array([0.0, 0.02 * ln, 0.5 * crown_start, crown_start, crown_start + 0.25 * (ln - crown_start),
                  crown_start + 0.55 * (ln - crown_start), crown_start + (0.85 - 0.1 * dome) * (ln - crown_start), ln])
    r = np.array([0.0, 0.5 * sd, 0.52 * sd, 0.6 * sd, 0.42 * cd, 0.5 * cd, 0.38 * cd, 0.0])
    mesh = g.lathe(r, x, sections=10)
    # Lobes: the crown is a few sub-florets; bulge the crown radially with a seeded pattern.
    lobes = int(rng.integers(4, 7))
    phase = _u(rng, 0.0, 2.0 * np.pi)
    v = mesh.vertices.copy()
    ang = np.arctan2(v[:, 2], v[:, 1])
    in_crown = np.clip((v[:, 0] - crown_start) / max(ln - crown_start, 1e-6), 0.0, 1.0)
    bulge = 1.0 + 0.12 * np.cos(lobes * ang + phase) * np.sin(np.pi * in_crown)
    v[:, 1:] *= bulge[:, None]
    return g._closed(trimesh.Trimesh(v, mesh.faces, process=True))


def broccoli_floret(rng: np.random.Generator) -> trimesh.Trimesh:
    """Crown 2.6-3.4 cm across, 3.8-4.8 cm long, stalk 0.9-1.3 cm thick."""
    return _floret(rng, (0.026, 0.034), (0.038, 0.048), (0.009, 0.013), dome=0.0)


def cauliflower_floret(rng: np.random.Generator) -> trimesh.Trimesh:
    """A compact curd floret: crown 2.6-3.4 cm, 3.2-4.0 cm long, stalk 1.0-1.4 cm, domed."""
    return _floret(rng, (0.026, 0.034), (0.032, 0.040), (0.010, 0.014), dome=1.0)


def melon_cube(rng: np.random.Generator) -> trimesh.Trimesh:
    """A hand-cut cube 2.0-2.8 cm on a side: corners off true by up to 1.5 mm."""
    side = _u(rng, 0.020, 0.028)
    corners = np.array([[sx, sy, sz] for sx in (-0.5, 0.5) for sy in (-0.5, 0.5) for sz in (-0.5, 0.5)]) * side
    corners[:, :2] += rng.uniform(-0.0015, 0.0015, size=(8, 2))
    corners[:, 0] *= _u(rng, 1.0, 1.2)  # one axis a little longer: a defined major axis
    return g.hull(corners)


def pineapple_chunk(rng: np.random.Generator) -> trimesh.Trimesh:
    """A chunk cut from a ring: a trapezoidal prism 2.4-3 cm long (radial), 1.6-2.2 cm wide,
    1.4-1.8 cm thick."""
    length, w_out, w_in, t = _u(rng, 0.024, 0.030), _u(rng, 0.018, 0.022), _u(rng, 0.012, 0.016), _u(rng, 0.014, 0.018)
    top = [[-0.5 * length, -0.5 * w_in], [-0.5 * length, 0.5 * w_in], [0.5 * length, -0.5 * w_out], [0.5 * length, 0.5 * w_out]]
    pts = [[x, y, z] for x, y in top for z in (-0.5 * t, 0.5 * t)]
    return g.hull(np.array(pts))


def carrot_stick(rng: np.random.Generator) -> trimesh.Trimesh:
    """A stick 5.5-6.5 cm long, 1.0-1.3 cm wide, 0.8-1.1 cm tall, tapering 15 % to one end,
    the outer (root surface) face rounded."""
    length, width, height = _u(rng, 0.055, 0.065), _u(rng, 0.010, 0.013), _u(rng, 0.008, 0.011)
    taper = _u(rng, 0.80, 0.9)
    arc = np.linspace(0.0, np.pi, 5)
    sec = [(-0.5, 0.0), (0.5, 0.0)] + [(0.5 * np.cos(a), 0.6 + 0.4 * np.sin(a)) for a in arc]
    pts = [[x * length, sy * width * s, sz * height * s] for x, s in ((-0.5, 1.0), (0.5, taper)) for sy, sz in sec]
    return g.hull(np.array(pts))


def berry(rng: np.random.Generator, diameter: tuple[float, float], elongation: tuple[float, float],
          flattening: tuple[float, float], fine: bool) -> trimesh.Trimesh:
    """A round berry, centred and axis-aligned: x its longest, z its shortest axis (it rests on
    that), radii 0.5*d*(elongation, 1, flattening)."""
    d = _u(rng, *diameter)
    e = _u(rng, *elongation)
    flat = _u(rng, *flattening)
    rings, segments = (12, 16) if fine else (6, 8)  # 162 vs 50 vertices
    return g.ellipsoid((0.5 * d * e, 0.5 * d, 0.5 * d * flat), rings, segments)


def grape(rng: np.random.Generator, fine: bool = False) -> trimesh.Trimesh:
    """Green seedless table grape lying on its side: 1.6-2.0 cm across, 1.15-1.35 x as long."""
    return berry(rng, (0.016, 0.020), (1.15, 1.35), (0.96, 1.0), fine)


def red_grape(rng: np.random.Generator, fine: bool = False) -> trimesh.Trimesh:
    """Red seedless table grape: rounder, 1.7-2.1 cm across, 1.05-1.2 x as long."""
    return berry(rng, (0.017, 0.021), (1.05, 1.20), (0.96, 1.0), fine)


def cherry_tomato(rng: np.random.Generator, fine: bool = False) -> trimesh.Trimesh:
    """A whole cherry tomato 2.2-3.0 cm across, oblate (0.85-0.95 as tall), resting on its
    blossom end; slightly oval in plan (1.0-1.06)."""
    return berry(rng, (0.022, 0.030), (1.0, 1.06), (0.85, 0.95), fine)


def kiwi_chunk(rng: np.random.Generator) -> trimesh.Trimesh:
    """Half of a peeled round 4.0-4.8 cm across (elliptic), 1.0-1.4 cm thick, lying on a
    round face."""
    d, t = _u(rng, 0.040, 0.048), _u(rng, 0.010, 0.014)
    ecc = _u(rng, 0.88, 0.96)
    phi = np.linspace(0.0, np.pi, 9)
    half = np.stack([0.5 * d * np.cos(phi), 0.5 * d * ecc * np.sin(phi) - 0.25 * d * ecc], 1)
    pts = [[x, y, z] for x, y in half for z in (-0.5 * t, 0.5 * t)]
    return g.hull(np.array(pts))


def strawberry_half(rng: np.random.Generator) -> trimesh.Trimesh:
    """A strawberry (2.6-3.4 cm long, 2.2-2.8 cm across, conical) halved lengthwise, lying on
    its cut face; the calyx end cut flat."""
    length, d = _u(rng, 0.026, 0.034), _u(rng, 0.022, 0.028)
    xs = np.linspace(0.0, 1.0, 6)
    radius = 0.5 * d * np.sqrt(np.clip(xs, 0.0, 1.0)) * (1.15 - 0.15 * xs)  # blunt cone
    radius[0] = 0.5 * d * 0.25  # the tip
    phi = np.linspace(0.0, np.pi, 6)
    pts = [[x * length, r * np.cos(p), r * np.sin(p)] for x, r in zip(xs, radius) for p in phi]
    return g.hull(np.array(pts))


# Romaine lettuce: a torn bite piece from the upper leaf carries a stretch of the midrib or of a
# main vein, a crisp strip standing on the lamina's upper side (the midrib thins from about a
# centimetre at the leaf's base to a couple of millimetres near its tip: an estimate for pieces
# torn from the upper leaf, as served). Its total thickness is drawn in this range [m]; at the
# low end it is no thicker than the sheet (a piece torn between veins).
LETTUCE_VEIN_M = (0.0015, 0.005)
# Its width across the piece [m]: a flat crest with a 1.2 mm flank on either side.
LETTUCE_VEIN_WIDTH_M = (0.005, 0.008)
VEIN_FLANK_M = 0.0012
# Where it runs, as a share of the piece's width either side of its middle.
VEIN_OFFSET_SHARE = 0.2


def _leaf(rng: np.random.Generator, length: tuple[float, float], width: tuple[float, float],
          thickness_m: float, radius: tuple[float, float],
          vein_m: tuple[float, float] | None = None,
          vein_width_m: tuple[float, float] = LETTUCE_VEIN_WIDTH_M,
          vein_offset_share: float = VEIN_OFFSET_SHARE) -> trimesh.Trimesh:
    """A torn leaf piece: rounded outline, 1-2 mm sheet, cupped across its width; with
    ``vein_m``, a vein of that total thickness and ``vein_width_m`` wide along its length
    (``LETTUCE_VEIN_*``), within ``vein_offset_share`` of the width either side of the piece's
    middle."""
    lx, ly = _u(rng, *length), _u(rng, *width)
    r = _u(rng, *radius)
    # Even: a flat strip at the bottom of the cup to rest on. A vein needs a finer grid across
    # the width (17 strips of under 2 mm, so its crest always holds a grid line).
    nv = 8 if vein_m is None else 18
    rounding = _u(rng, 0.3, 0.5)

    def outline(v: np.ndarray) -> np.ndarray:
        return 1.0 - rounding + rounding * np.sin(np.pi * np.clip(v, 0.0, 1.0)) ** 0.5

    def mid(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        y = (v - 0.5) * ly
        return np.stack([(u - 0.5) * lx * outline(v), y, y**2 / (2.0 * r)], -1)

    def normal(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        y = (v - 0.5) * ly
        n = np.stack([0.0 * u, -y / r, np.ones_like(u)], -1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    above: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None
    if vein_m is not None:
        height = max(0.0, _u(rng, *vein_m) - thickness_m)
        vein_w = _u(rng, *vein_width_m)
        y_vein = _u(rng, -vein_offset_share, vein_offset_share) * ly

        def vein(u: np.ndarray, v: np.ndarray) -> np.ndarray:
            off = np.abs((v - 0.5) * ly - y_vein)  # distance across the piece from its line
            return height * np.clip((0.5 * vein_w - off) / VEIN_FLANK_M, 0.0, 1.0)

        above = vein

    return g.thick_sheet(mid, normal, thickness_m, 2, nv, above_m=above)


def kale_leaf(rng: np.random.Generator) -> trimesh.Trimesh:
    """Curly kale piece 3.0-3.7 x 2.5-3.2 cm, 2 mm envelope, strongly cupped (R 4-7 cm)."""
    return _leaf(rng, (0.030, 0.037), (0.025, 0.032), 0.0020, (0.04, 0.07))


def lettuce_leaf(rng: np.random.Generator, vein_m: tuple[float, float] = LETTUCE_VEIN_M,
                 vein_width_m: tuple[float, float] = LETTUCE_VEIN_WIDTH_M,
                 vein_offset_share: float = VEIN_OFFSET_SHARE) -> trimesh.Trimesh:
    """Romaine piece 3.2-3.7 x 2.8-3.4 cm, 1.5 mm, gently cupped (R 6-12 cm), with a vein
    1.5-5 mm thick and 5-8 mm wide along its length (``LETTUCE_VEIN_M``)."""
    return _leaf(rng, (0.032, 0.037), (0.028, 0.034), 0.0015, (0.06, 0.12),
                 vein_m=vein_m, vein_width_m=vein_width_m, vein_offset_share=vein_offset_share)


def spinach_leaf(rng: np.random.Generator) -> trimesh.Trimesh:
    """Baby spinach leaf 3.0-3.7 x 2.2-2.8 cm, 1.2 mm, gently cupped (R 8-15 cm)."""
    return _leaf(rng, (0.030, 0.037), (0.022, 0.028), 0.0012, (0.08, 0.15))
