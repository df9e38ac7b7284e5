"""Mesh building blocks for food items (trimesh), and the item-frame convention.

Every food's shape is built from a few primitives here: a thick sheet over a curved mid-surface
(leaves, pepper strips, celery's C-section), a lathe (florets), an ellipsoid (grapes, tomatoes)
and the convex hull of a point set (slices, sticks, cubes, chunks). ``to_item_frame`` puts any
closed mesh into the item frame: resting on its stable convex-hull face nearest to the way it
was built, x along the footprint's major axis, origin at the bounding-box centre (so the
item-frame origin sits ``half_extent_z`` above the plate when resting).

Meshes are kept coarse on purpose (tens of vertices): collision parts must stay small for
MuJoCo, and coarse facets give coacd clean planes to cut along.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from biteband_sim._lazy import lazy_import

trimesh = lazy_import("trimesh")

from biteband_sim.errors import ConfigError
from biteband_sim.foods.base import ConvexPart, VisualMesh

# Plane-membership tolerance for convexity checks and face grouping [m].
PLANE_TOL_M = 1e-9

SurfaceFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


def thick_sheet(mid: SurfaceFn, normal: SurfaceFn, thickness_m: float, nu: int, nv: int,
                above_m: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None
                ) -> trimesh.Trimesh:
    """A closed sheet of ``thickness_m`` around the mid-surface ``mid(u, v)`` (u, v in [0, 1]).

    ``mid`` and ``normal`` map (nu, nv) parameter grids to (nu, nv, 3) points and unit normals.
    The sheet is the mid-surface offset by +-thickness/2 along the normal, closed by side walls.
    ``above_m`` (optional) maps the grids to (nu, nv) extra thickness [m, >= 0] added on the
    top side only (a vein standing on a leaf), so the underside the sheet rests on is unchanged.
    """
    u, v = np.meshgrid(np.linspace(0.0, 1.0, nu), np.linspace(0.0, 1.0, nv), indexing="ij")
    p, n = mid(u, v), normal(u, v)
    top, bottom = p + 0.5 * thickness_m * n, p - 0.5 * thickness_m * n
    if above_m is not None:
        extra = np.asarray(above_m(u, v), dtype=float)
        if extra.shape != u.shape or np.any(extra < 0.0):
            raise ConfigError("thick_sheet: above_m must give (nu, nv) thicknesses >= 0")
        top = top + extra[..., None] * n
    vertices = np.concatenate([top.reshape(-1, 3), bottom.reshape(-1, 3)])

    def idx(i: int, j: int, layer: int) -> int:
        return layer * nu * nv + i * nv + j

    faces = []
    for i in range(nu - 1):
        for j in range(nv - 1):
            a, b, c, d = idx(i, j, 0), idx(i + 1, j, 0), idx(i + 1, j + 1, 0), idx(i, j + 1, 0)
            faces += [[a, b, c], [a, c, d]]
            a, b, c, d = idx(i, j, 1), idx(i + 1, j, 1), idx(i + 1, j + 1, 1), idx(i, j + 1, 1)
            faces += [[a, c, b], [a, d, c]]
    loop = ([(i, 0) for i in range(nu - 1)] + [(nu - 1, j) for j in range(nv - 1)]
            + [(i, nv - 1) for i in range(nu - 1, 0, -1)] + [(0, j) for j in range(nv - 1, 0, -1)])
    for k, (i0, j0) in enumerate(loop):
        i1, j1 = loop[(k + 1) % len(loop)]
        a, b, c, d = idx(i0, j0, 0), idx(i1, j1, 0), idx(i1, j1, 1), idx(i0, j0, 1)
        faces += [[a, d, c], [a, c, b]]
    return _closed(trimesh.Trimesh(vertices, np.asarray(faces), process=True))


def vertical_chord_m(vertices_m: np.ndarray, faces: np.ndarray, x_m: float, y_m: float) -> float:
    """Length of the vertical chord through a closed mesh at (x, y): the spread of the heights
    where the vertical line meets its triangles (0 if it misses)."""
    tri = np.asarray(vertices_m)[np.asarray(faces)]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    v0, v1 = b[:, :2] - a[:, :2], c[:, :2] - a[:, :2]
    w = np.array([x_m, y_m]) - a[:, :2]
    det = v0[:, 0] * v1[:, 1] - v0[:, 1] * v1[:, 0]
    ok = np.abs(det) > 1e-15
    safe = np.where(ok, det, 1.0)
    s = np.where(ok, (w[:, 0] * v1[:, 1] - w[:, 1] * v1[:, 0]) / safe, -1.0)
    t = np.where(ok, (v0[:, 0] * w[:, 1] - v0[:, 1] * w[:, 0]) / safe, -1.0)
    hit = ok & (s >= 0.0) & (t >= 0.0) & (s + t <= 1.0)
    z = (a[:, 2] + s * (b[:, 2] - a[:, 2]) + t * (c[:, 2] - a[:, 2]))[hit]
    return float(np.ptp(z)) if z.size >= 2 else 0.0


def lathe(radius_m: np.ndarray, axial_m: np.ndarray, sections: int) -> trimesh.Trimesh:
    """Solid of revolution about +x of the profile (axial_m[k], radius_m[k]); both ends closed.

    The profile must start and end at radius 0 (the poles).
    """
    if radius_m[0] != 0.0 or radius_m[-1] != 0.0:
        raise ConfigError("lathe profile must start and end on the axis (radius 0)")
    line = np.column_stack([radius_m, axial_m])
    mesh = trimesh.creation.revolve(line, sections=sections)  # about +z
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))  # z -> x
    return _closed(mesh)


def ellipsoid(radii_m: tuple[float, float, float], rings: int, segments: int) -> trimesh.Trimesh:
    """UV ellipsoid with poles on the x axis: 2 + rings*segments vertices.

    With an even ``rings`` and the half-segment phase, a face lies flat at the bottom (z = min),
    so the coarse hull rests instead of rocking on an edge.
    """
    rx, ry, rz = radii_m
    theta = np.linspace(0.0, np.pi, rings + 2)[1:-1]
    phi = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False) + np.pi / segments
    t, f = np.meshgrid(theta, phi, indexing="ij")
    ring = np.stack([rx * np.cos(t), ry * np.sin(t) * np.cos(f), rz * np.sin(t) * np.sin(f)], -1)
    vertices = np.concatenate([[[rx, 0, 0]], ring.reshape(-1, 3), [[-rx, 0, 0]]])
    return hull(vertices)


def hull(points_m: np.ndarray) -> trimesh.Trimesh:
    """Convex hull of a point set (closed, outward, convex)."""
    return trimesh.Trimesh(np.asarray(points_m, dtype=float), process=True).convex_hull


def _closed(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    mesh.merge_vertices()
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.remove_unreferenced_vertices()
    trimesh.repair.fix_normals(mesh)
    if not mesh.is_volume:
        raise ConfigError("food mesh is not a closed, consistently oriented volume")
    return mesh


def to_item_frame(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """A copy of ``mesh`` in the item frame: resting on its stable hull face nearest to -z,
    x along the footprint's major axis, origin at the bounding-box centre."""
    mesh = mesh.copy()
    mesh.apply_transform(_rest_transform(mesh))
    xy = mesh.convex_hull.vertices[:, :2]
    cov = np.cov((xy - xy.mean(axis=0)).T)
    w, vec = np.linalg.eigh(cov)
    major = vec[:, int(np.argmax(w))]
    if major[0] < 0.0 or (major[0] == 0.0 and major[1] < 0.0):
        major = -major  # a fixed sign: same mesh, same frame
    yaw = -np.arctan2(major[1], major[0])
    mesh.apply_transform(trimesh.transformations.rotation_matrix(yaw, [0, 0, 1]))
    lo, hi = mesh.bounds
    mesh.apply_translation(-0.5 * (lo + hi))
    return mesh


def _rest_transform(mesh: trimesh.Trimesh) -> np.ndarray:
    """Rotation putting the stable hull face closest to the mesh's -z onto the plate."""
    h = mesh.convex_hull
    com = mesh.center_mass
    normals = np.round(h.face_normals, 6)
    keys, inverse = np.unique(normals, axis=0, return_inverse=True)
    down = np.array([0.0, 0.0, -1.0])
    order = np.argsort(-(keys @ down))
    for k in order:
        n = h.face_normals[inverse.ravel() == k].mean(axis=0)
        n /= np.linalg.norm(n)
        pts = h.vertices[np.unique(h.faces[inverse.ravel() == k])]
        if len(pts) < 3:
            continue
        # Stable if the centre of mass projects inside the face polygon by 10 um or more. A
        # finely faceted underside (a cupped leaf's 2 mm strips) may put the centre of mass
        # within a fraction of a millimetre of the edge between two faces: a wider margin
        # rejects both and stands the piece on its edge.
        e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        uv = np.stack([(pts - com) @ e1, (pts - com) @ e2], axis=1)
        if _inside_convex_polygon(uv, margin=1e-5):
            return trimesh.geometry.align_vectors(n, down)
    raise ConfigError("food mesh has no stable resting face")


def _inside_convex_polygon(uv: np.ndarray, margin: float) -> bool:
    """Whether the origin lies inside the convex hull of 2-D points by at least ``margin``."""
    c = uv.mean(axis=0)
    q = uv[np.argsort(np.arctan2(uv[:, 1] - c[1], uv[:, 0] - c[0]))]
    for a, b in zip(q, np.roll(q, -1, axis=0)):
        edge = b - a
        length = float(np.linalg.norm(edge))
        if length < 1e-12:
            continue
        # Signed distance of the origin to the edge line, positive inside (counter-clockwise).
        if (edge[0] * (0.0 - a[1]) - edge[1] * (0.0 - a[0])) / length < margin:
            return False
    return True


def convex_part(mesh: trimesh.Trimesh) -> ConvexPart:
    """The convex hull of ``mesh`` as a ConvexPart (closed, outward triangles)."""
    h = mesh.convex_hull
    return ConvexPart(np.asarray(h.vertices, dtype=float).copy(), np.asarray(h.faces, dtype=np.int64).copy())


def part_from_points(points_m: np.ndarray) -> ConvexPart:
    return convex_part(trimesh.Trimesh(np.asarray(points_m, dtype=float), process=False))


def visual_from(mesh: trimesh.Trimesh) -> VisualMesh:
    return VisualMesh(np.asarray(mesh.vertices, dtype=float).copy(), np.asarray(mesh.faces, dtype=np.int64).copy())


def transform_part(part: ConvexPart, scale: np.ndarray, shift_m: np.ndarray) -> ConvexPart:
    """Part scaled per axis (positive factors keep it convex and outward) then shifted."""
    return ConvexPart(part.vertices_m * scale + shift_m, part.faces.copy())


def transform_visual(visual: VisualMesh, scale: np.ndarray, shift_m: np.ndarray) -> VisualMesh:
    return VisualMesh(visual.vertices_m * scale + shift_m, visual.faces.copy())


def max_plane_violation_m(part: ConvexPart) -> float:
    """Largest distance [m] by which any vertex lies outside any face plane (0 for convex)."""
    v = part.vertices_m[part.faces]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    d = np.einsum("ij,ij->i", n, v[:, 0])
    return float(np.max(part.vertices_m @ n.T - d))
