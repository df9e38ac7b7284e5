"""The food interface: what the scene and the skewer physics need to know about one item.

A food *type* (``FoodType``) samples concrete *items* (``FoodItem``) from a seeded generator:
geometry (convex collision parts in the item frame), material parameters with units, and a
pose on the plate. The scene builds bodies from an item without knowing which food it is; the
skewer model reads only ``FoodMaterial``.

Item frame: origin at the centre of mass region (geometric centre), x along the major axis,
z up when the item rests on the plate.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass

import numpy as np

from biteband_sim.errors import ConfigError


@dataclass(frozen=True)
class FoodMaterial:
    """Physical parameters of one item's material. Every field carries its unit.

    Attributes:
        density_kg_m3: bulk density, so that mass = density x collision volume.
        friction_plate: Coulomb sliding friction against ceramic/plastic plates.
        friction_steel: Coulomb sliding friction against the steel tines (sets the grip).
        puncture_force_n: force one tine tip must exert on the surface to break skin and flesh.
        cutting_force_n: axial resistance of one tine cutting deeper once through the skin.
        grip_n_per_m: maximum axial holding force per metre of inserted tine, per tine
            (friction of the flesh closing on the tine).
        tear_n_per_m: lateral force per metre of inserted tine, per tine, at which the flesh
            tears and the channel widens.
        solref: MuJoCo contact (timeconst [s], dampratio) approximating the item's softness.
        solimp: MuJoCo contact impedance (dmin, dmax, width [m], midpoint, power).
        skin_tear_force_n: lateral force [N] per inserted tine that the skin (or, for a leaf, the
            whole lamina) carries at the entry point before it tears, on top of
            ``tear_n_per_m * inserted length``; 0 for cut flesh without skin.
        fracture_stress_pa: tensile (net-section) fracture stress [Pa] of a brittle item: tines
            wedging it split it along the plane of the tine row when the lateral force across
            that plane exceeds ``fracture_stress_pa * ligament area``
            (``FoodItem.split_force_n``). None: the item does not split (soft/fibrous flesh
            tears instead).
        rolling_friction_m: MuJoCo rolling friction [m] (rolling-resistance lever arm: torque =
            this x normal force), for round items that roll on the plate; use with condim 6.
            None: the item does not roll (condim 4 is enough).
        firmness_pa: the flesh's penetrometer firmness pressure [Pa] the forces above derive
            from (documentation and diagnostics; the skewer model need not read it).
    """

    density_kg_m3: float
    friction_plate: float
    friction_steel: float
    puncture_force_n: float
    cutting_force_n: float
    grip_n_per_m: float
    tear_n_per_m: float
    solref: tuple[float, float]
    solimp: tuple[float, float, float, float, float]
    skin_tear_force_n: float = 0.0
    fracture_stress_pa: float | None = None
    rolling_friction_m: float | None = None
    firmness_pa: float | None = None

    def __post_init__(self) -> None:
        positive = {
            "density_kg_m3": self.density_kg_m3,
            "friction_plate": self.friction_plate,
            "friction_steel": self.friction_steel,
            "puncture_force_n": self.puncture_force_n,
            "cutting_force_n": self.cutting_force_n,
            "grip_n_per_m": self.grip_n_per_m,
            "tear_n_per_m": self.tear_n_per_m,
        }
        for name, value in positive.items():
            if not (np.isfinite(value) and value > 0.0):
                raise ConfigError(f"FoodMaterial.{name} must be finite and > 0, got {value}")
        if self.cutting_force_n > self.puncture_force_n:
            raise ConfigError("FoodMaterial.cutting_force_n must not exceed puncture_force_n")
        if not (np.isfinite(self.skin_tear_force_n) and self.skin_tear_force_n >= 0.0):
            raise ConfigError(
                f"FoodMaterial.skin_tear_force_n must be finite and >= 0, got {self.skin_tear_force_n}")
        optional = {
            "fracture_stress_pa": self.fracture_stress_pa,
            "rolling_friction_m": self.rolling_friction_m,
            "firmness_pa": self.firmness_pa,
        }
        for name, value in optional.items():
            if value is not None and not (np.isfinite(value) and value > 0.0):
                raise ConfigError(f"FoodMaterial.{name} must be None or finite and > 0, got {value}")
        timeconst, dampratio = self.solref
        if not (timeconst > 0.0 and dampratio > 0.0):
            raise ConfigError(f"FoodMaterial.solref must be (timeconst > 0, dampratio > 0), got {self.solref}")
        dmin, dmax, width = self.solimp[:3]
        if not (0.0 < dmin <= dmax < 1.0 and width > 0.0):
            raise ConfigError(
                f"FoodMaterial.solimp must have 0 < dmin <= dmax < 1 and width > 0, got {self.solimp}")


@dataclass(frozen=True)
class ConvexPart:
    """One convex collision part in the item frame, as a triangle mesh.

    Attributes:
        vertices_m: (n, 3) vertex positions in [m].
        faces: (m, 3) vertex indices of outward-facing triangles.
    """

    vertices_m: np.ndarray  # (n, 3)
    faces: np.ndarray  # (m, 3)

    @property
    def volume_m3(self) -> float:
        """Enclosed volume by the divergence theorem (faces must be closed and outward)."""
        v = self.vertices_m[self.faces]  # (m, 3, 3)
        return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)


@dataclass(frozen=True)
class VisualMesh:
    """A render-only triangle mesh in the item frame (need not be convex).

    Attributes:
        vertices_m: (n, 3) vertex positions in [m].
        faces: (m, 3) vertex indices, outward-facing triangles.
    """

    vertices_m: np.ndarray  # (n, 3)
    faces: np.ndarray  # (m, 3)


@dataclass(frozen=True)
class FoodItem:
    """One concrete item on the plate.

    Attributes:
        food: food type name (one of the modelled names).
        parts: convex collision parts in the item frame.
        material: material parameters.
        rgba: visual colour (0..1).
        pos_m: item-frame origin in the plate frame (x, y on the plate, z above its surface).
        yaw_rad: rotation of the item's major axis about the plate's vertical.
        visual: optional render-only mesh (None: render the collision parts).
        ripeness: where this item lies in its type's firmness range, 0 = firmest (unripe /
            freshest) .. 1 = softest (ripe / least turgid); it set the material above.
        arch_give_m: how far the item's crown gives under one tine's puncture load where it
            bridges the gap between its supports (a pepper strip or celery's C resting on its
            edges, ``foods/arch.py``) [m]; 0 for items resting on their underside.
        sheet: the item is a leaf modelled as a sheet (a lamina, cut by a punch only over a
            support that gives, ``physics/skewer.py``).
    """

    food: str
    parts: tuple[ConvexPart, ...]
    material: FoodMaterial
    rgba: tuple[float, float, float, float]
    pos_m: np.ndarray  # (3,)
    yaw_rad: float
    visual: VisualMesh | None = None
    ripeness: float = 0.5
    arch_give_m: float = 0.0
    sheet: bool = False

    @property
    def volume_m3(self) -> float:
        return sum(p.volume_m3 for p in self.parts)

    @property
    def mass_kg(self) -> float:
        return self.material.density_kg_m3 * self.volume_m3

    @property
    def half_extent_z_m(self) -> float:
        """Half of the item's vertical extent (item frame), for placing and aiming."""
        z = np.concatenate([p.vertices_m[:, 2] for p in self.parts])
        return float(0.5 * (z.max() - z.min()))

    @property
    def extents_m(self) -> np.ndarray:
        """Full extents (x, y, z) of the collision parts' bounding box in the item frame. (3,)"""
        v = np.concatenate([p.vertices_m for p in self.parts])
        return v.max(axis=0) - v.min(axis=0)

    def ligament_area_m2(self, row_dir_item: np.ndarray) -> float:
        """Area [m^2] of the item's cross-section in the vertical plane through the item origin
        that contains ``row_dir_item`` (the tine row direction, item frame; its z is ignored).

        This is the plane a row of tines wedges open. Summed over the convex parts (their small
        overlaps, if any, count twice).
        """
        d = np.asarray(row_dir_item, dtype=float).copy()
        d[2] = 0.0
        if not np.linalg.norm(d) > 0.0:
            raise ConfigError(f"row_dir_item must have a horizontal component, got {row_dir_item}")
        d /= np.linalg.norm(d)
        normal = np.array([-d[1], d[0], 0.0])
        return float(sum(_section_area(p, normal, d) for p in self.parts))

    def split_force_n(self, row_dir_item: np.ndarray) -> float | None:
        """Lateral force [N] across the tine row plane at which a brittle item splits along it:
        ``material.fracture_stress_pa * ligament_area_m2(row_dir_item)``; None if the item
        does not split."""
        stress = self.material.fracture_stress_pa
        if stress is None:
            return None
        return stress * self.ligament_area_m2(row_dir_item)


def _section_area(part: ConvexPart, normal: np.ndarray, in_plane: np.ndarray) -> float:
    """Area of the convex part cut by the plane through the origin with unit ``normal``."""
    v = part.vertices_m
    s = v @ normal
    edges = np.concatenate([part.faces[:, [0, 1]], part.faces[:, [1, 2]], part.faces[:, [2, 0]]])
    a, b = s[edges[:, 0]], s[edges[:, 1]]
    crossing = (a * b) < 0.0
    points = [v[edges[crossing, 0]] + (a[crossing] / (a[crossing] - b[crossing]))[:, None]
              * (v[edges[crossing, 1]] - v[edges[crossing, 0]])]
    points.append(v[np.abs(s) <= 1e-12])
    p = np.concatenate(points)
    if len(p) < 3:
        return 0.0
    up = np.cross(normal, in_plane)
    uv = np.stack([p @ in_plane, p @ up], axis=1)
    # Convex polygon area: sort around the centroid, shoelace.
    c = uv.mean(axis=0)
    order = np.argsort(np.arctan2(uv[:, 1] - c[1], uv[:, 0] - c[0]))
    q = uv[order]
    return float(0.5 * abs(np.dot(q[:, 0], np.roll(q[:, 1], -1)) - np.dot(q[:, 1], np.roll(q[:, 0], -1))))


class FoodType(abc.ABC):
    """A modelled food type: samples items from a seeded generator."""

    name: str

    def describe(self) -> dict:
        """Nominal parameters with units and sources, for ``biteband foods`` (JSON-ready)."""
        return {"name": self.name}

    @abc.abstractmethod
    def sample(self, rng: np.random.Generator) -> FoodItem:
        """Draw one item (size, shape, ripeness, pose) from ``rng``."""


def box_part(size_m: tuple[float, float, float]) -> ConvexPart:
    """A closed box mesh of full extents ``size_m`` centred at the origin."""
    hx, hy, hz = (0.5 * s for s in size_m)
    vertices = np.array(
        [[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    )
    # vertex index = 4*ix + 2*iy + iz with i* in {0: -, 1: +}
    faces = np.array(
        [
            [0, 1, 3], [0, 3, 2],  # -x
            [4, 6, 7], [4, 7, 5],  # +x
            [0, 4, 5], [0, 5, 1],  # -y
            [2, 3, 7], [2, 7, 6],  # +y
            [0, 2, 6], [0, 6, 4],  # -z
            [1, 5, 7], [1, 7, 3],  # +z
        ]
    )
    return ConvexPart(vertices, faces)
