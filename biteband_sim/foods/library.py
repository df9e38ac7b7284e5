"""``LibraryFood``: the FoodType that samples items of one ``FoodSpec``.

One item, from one seeded generator:
1. a shape: convex foods draw their shape parameters per item; concave foods (florets, strips,
   celery, leaves) pick one of ``N_SHAPE_VARIANTS`` seeded shapes per type, so that coacd runs
   at most that many times per type (and never again once cached), whatever the number of items;
2. the mesh goes into the item frame, then into convex collision parts (its hull, or coacd);
3. a per-axis size jitter (+-``SIZE_JITTER``) scales parts and visual mesh (a positive
   per-axis scale keeps parts convex and outward), so even two items of the same shape variant
   differ;
4. ripeness ~ U(0, 1) sets the material and tints the colour; the pose is drawn last.
"""

from __future__ import annotations

import hashlib

import numpy as np
from biteband_sim._lazy import lazy_import

trimesh = lazy_import("trimesh")

from biteband_sim.foods import arch, geometry
from biteband_sim.foods.base import ConvexPart, FoodItem, FoodType
from biteband_sim.foods.decompose import decompose
from biteband_sim.foods.spec import FoodSpec

N_SHAPE_VARIANTS = 8  # seeded shapes per concave type (coacd runs per type, once, cached)
SIZE_JITTER = 0.05  # +-5 % per axis on top of the shape's own size range
CENTRE_OFFSET_M = 0.01  # the item lands within 1 cm of the plate centre
YAW_RANGE_RAD = np.pi  # any orientation of the major axis on the plate


def _type_salt(name: str) -> int:
    """A stable integer per food name (Python's hash() is salted per process)."""
    return int.from_bytes(hashlib.sha256(name.encode()).digest()[:8], "little")


class LibraryFood(FoodType):
    """A food type defined by a ``FoodSpec``."""

    spec: FoodSpec

    def __init__(self, spec: FoodSpec) -> None:
        self.spec = spec
        self.name = spec.name

    @property
    def _variants(self) -> dict[int, tuple[tuple[ConvexPart, ...], trimesh.Trimesh]]:
        # Created lazily, so subclasses that skip __init__ (class-level spec) still work.
        return self.__dict__.setdefault("_variant_memo", {})

    # -- geometry ------------------------------------------------------------------------------
    def shape_variant(self, k: int) -> tuple[tuple[ConvexPart, ...], trimesh.Trimesh]:
        """Convex parts and item-frame mesh of concave shape variant ``k`` (memoised)."""
        if k not in self._variants:
            rng = np.random.default_rng([_type_salt(self.name), k])
            mesh = geometry.to_item_frame(self.spec.shape(rng))
            self._variants[k] = (decompose(mesh), mesh)
        return self._variants[k]

    def _geometry(self, rng: np.random.Generator) -> tuple[tuple[ConvexPart, ...], trimesh.Trimesh]:
        if self.spec.concave:
            return self.shape_variant(int(rng.integers(N_SHAPE_VARIANTS)))
        seed = int(rng.integers(2**63))
        if self.spec.rolls:
            # Round items: a coarse collision hull scaled to the fine mesh's volume (so mass and
            # contact match what the camera sees), the fine mesh for rendering. Both are built
            # axis-aligned and centred, resting on their shortest axis.
            coarse = self.spec.shape(np.random.default_rng(seed))
            fine = self.spec.shape(np.random.default_rng(seed), fine=True)  # type: ignore[call-arg]
            coarse.apply_scale((fine.volume / coarse.volume) ** (1.0 / 3.0))
            return (geometry.convex_part(coarse),), fine
        mesh = geometry.to_item_frame(self.spec.shape(np.random.default_rng(seed)))
        return (geometry.convex_part(mesh),), mesh

    # -- sampling ------------------------------------------------------------------------------
    def sample(self, rng: np.random.Generator) -> FoodItem:
        parts, mesh = self._geometry(rng)
        scale = 1.0 + SIZE_JITTER * rng.uniform(-1.0, 1.0, size=3)
        origin = np.zeros(3)
        parts = tuple(geometry.transform_part(p, scale, origin) for p in parts)
        visual = geometry.transform_visual(geometry.visual_from(mesh), scale, origin)
        ripeness = float(rng.uniform(0.0, 1.0))
        rgba = self.spec.rgba(ripeness, rng)
        volume = sum(p.volume_m3 for p in parts)
        mass = self.spec.density_kg_m3() * volume
        extents = np.ptp(np.concatenate([p.vertices_m for p in parts]), axis=0)
        material = self.spec.material_for(ripeness, mass_kg=mass,
                                          rolling_radius_m=0.25 * float(extents[1] + extents[2]))
        offset = CENTRE_OFFSET_M * rng.uniform(-1.0, 1.0, size=2)
        yaw = float(rng.uniform(-0.5 * YAW_RANGE_RAD, 0.5 * YAW_RANGE_RAD))
        z_min = float(min(p.vertices_m[:, 2].min() for p in parts))
        give = (arch.crown_give_m(visual.vertices_m, visual.faces, material.puncture_force_n,
                                  self.spec.modulus_pa(ripeness)) if self.spec.arches else 0.0)
        return FoodItem(
            food=self.name, parts=parts, material=material, rgba=rgba,
            pos_m=np.array([offset[0], offset[1], -z_min]), yaw_rad=yaw,
            visual=visual, ripeness=ripeness, arch_give_m=give,
            sheet=self.spec.lamina is not None,
        )

    def describe(self) -> dict:
        """Nominal (mid-ripeness) parameters with units and sources, JSON-ready."""
        s = self.spec
        mat = s.material_for(0.5)
        derived = "derived (foods/scaling.py) from "
        firm_src = (f"lamina punch {s.lamina.punch_firm_n_per_m:g}-{s.lamina.punch_soft_n_per_m:g} N/m"
                    if s.lamina else
                    f"flesh {s.flesh.firm_n:g}-{s.flesh.soft_n:g} N on {s.flesh.diameter_m * 1e3:g} mm")  # type: ignore[union-attr]
        skin_src = (f"; skin {s.skin.firm_n:g}-{s.skin.soft_n:g} N on {s.skin.diameter_m * 1e3:g} mm"
                    if s.skin else "")
        params = {
            "density_kg_m3": (mat.density_kg_m3, "kg/m^3",
                              s.density.source if s.density else
                              f"areal mass {s.lamina.areal_density_kg_m2 * 1e3:g} g/m^2 over the "  # type: ignore[union-attr]
                              f"{s.lamina.model_thickness_m * 1e3:g} mm simulated sheet; {s.lamina.source}"),  # type: ignore[union-attr]
            "friction_plate": (mat.friction_plate, "-", s.friction_plate.source),
            "friction_steel": (mat.friction_steel, "-", s.friction_steel.source),
            "firmness_pa": (mat.firmness_pa, "Pa",
                            (s.lamina.source if s.lamina else s.flesh.source)),  # type: ignore[union-attr]
            "puncture_force_n": (mat.puncture_force_n, "N", derived + firm_src + skin_src),
            "cutting_force_n": (mat.cutting_force_n, "N", derived + firm_src),
            "grip_n_per_m": (mat.grip_n_per_m, "N/m", derived + firm_src + " x friction_steel"),
            "tear_n_per_m": (mat.tear_n_per_m, "N/m", derived + firm_src),
            "skin_tear_force_n": (mat.skin_tear_force_n, "N",
                                  derived + ("skin" + skin_src if s.skin else
                                             "lamina punch strength" if s.lamina else "no skin: 0")),
            "fracture_stress_pa": (mat.fracture_stress_pa, "Pa",
                                   s.fracture_stress.source if s.fracture_stress else "not brittle: None"),
            "rolling_friction_m": (mat.rolling_friction_m, "m",
                                   "Hertz contact x hysteresis (Tabor 1955; Johnson 1985), 10 g / 1 cm berry; per item from its size"
                                   if s.rolls else "does not roll: None"),
            "modulus_pa": (s.modulus.value, "Pa", s.modulus.source),
            "solref": (list(mat.solref), "(s, -)", "derived from modulus_pa (foods/scaling.py)"),
            "solimp": (list(mat.solimp), "(-, -, m, -, -)", "derived from modulus_pa (foods/scaling.py)"),
        }
        return {
            "name": s.name,
            "cut": s.cut,
            "ripeness": s.ripeness_means,
            "decomposed": s.concave,
            "parameters": {k: {"value": v, "unit": u, "source": src} for k, (v, u, src) in params.items()},
        }
