"""A food type as data: literature figures with units and sources, a shape, and the rules that
turn them into one item's ``FoodMaterial``.

``FoodSpec`` holds what a food-science table would: density, friction, a penetrometer firmness
range (firm/unripe end to soft/ripe end), a skin or leaf-lamina break force where the tines meet
one, a Young's modulus, a fracture stress for brittle items. ``material_for`` applies the
tine scaling of ``scaling.py``; nothing here knows about strategies or outcomes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from biteband_sim._lazy import lazy_import

trimesh = lazy_import("trimesh")

from biteband_sim.errors import ConfigError
from biteband_sim.foods import scaling
from biteband_sim.foods.base import FoodMaterial


@dataclass(frozen=True)
class Figure:
    """A single literature value with its unit and source."""

    value: float
    unit: str
    source: str


@dataclass(frozen=True)
class Probe:
    """A penetrometer / puncture reading range: ``firm_n`` at ripeness 0, ``soft_n`` at 1.

    Attributes:
        firm_n, soft_n: peak force [N] at the firm and soft ends of the range.
        diameter_m: flat probe diameter [m].
        source: where the range comes from.
    """

    firm_n: float
    soft_n: float
    diameter_m: float
    source: str

    def __post_init__(self) -> None:
        if not (self.firm_n >= self.soft_n > 0.0 and self.diameter_m > 0.0):
            raise ConfigError(f"Probe needs firm_n >= soft_n > 0 and diameter > 0, got {self}")

    def force_n(self, ripeness: float) -> float:
        """Geometric interpolation firm -> soft (firmness falls roughly exponentially)."""
        return self.firm_n * (self.soft_n / self.firm_n) ** ripeness


@dataclass(frozen=True)
class Lamina:
    """A leaf modelled as a thicker sheet than it is (see docs/foods.md).

    Attributes:
        punch_firm_n_per_m, punch_soft_n_per_m: punch strength [N per m of punch perimeter].
        thickness_m: real lamina thickness [m].
        areal_density_kg_m2: fresh mass per leaf area [kg/m^2].
        model_thickness_m: thickness of the simulated sheet [m] (density is scaled to it).
        source: where the figures come from.
    """

    punch_firm_n_per_m: float
    punch_soft_n_per_m: float
    thickness_m: float
    areal_density_kg_m2: float
    model_thickness_m: float
    source: str

    def punch_n_per_m(self, ripeness: float) -> float:
        return self.punch_firm_n_per_m * (self.punch_soft_n_per_m / self.punch_firm_n_per_m) ** ripeness


ShapeFn = Callable[[np.random.Generator], "trimesh.Trimesh"]


@dataclass(frozen=True)
class FoodSpec:
    """Everything that defines one food type.

    Attributes:
        name: the food's name (one of the 18).
        cut: how it is cut for feeding, in words.
        shape: draws a closed mesh in its nominal resting pose.
        concave: True when the shape needs a coacd decomposition.
        rolls: True for round items (a rolling-friction lever arm is derived).
        density: bulk density [kg/m^3] (None for leaves: from ``lamina``).
        friction_plate, friction_steel: Coulomb coefficients vs glazed ceramic / steel.
        modulus: Young's modulus [Pa] of the flesh at mid ripeness (contact softness).
        flesh: penetrometer range of the flesh (None for leaves).
        skin: puncture range of a skin the tines meet first (None: cut flesh on top).
        lamina: leaf figures (leaves only).
        fracture_stress: tensile fracture stress [Pa] of brittle flesh (None: does not split).
        rgba_firm, rgba_soft: colour at ripeness 0 and 1.
        ripeness_means: what ripeness 0..1 stands for for this food, in words.
        arches: the cut rests on two edges with a gap beneath, bridging it like a beam (pepper
            strips, celery's C-section), so its crown gives under a tine (``foods/arch.py``).
    """

    name: str
    cut: str
    shape: ShapeFn
    concave: bool
    rolls: bool
    density: Figure | None
    friction_plate: Figure
    friction_steel: Figure
    modulus: Figure
    flesh: Probe | None
    skin: Probe | None
    lamina: Lamina | None
    fracture_stress: Figure | None
    rgba_firm: tuple[float, float, float, float]
    rgba_soft: tuple[float, float, float, float]
    ripeness_means: str
    arches: bool = False

    def __post_init__(self) -> None:
        if (self.flesh is None) == (self.lamina is None):
            raise ConfigError(f"{self.name}: exactly one of flesh (fruit/vegetable) or lamina (leaf)")
        if (self.density is None) != (self.lamina is not None):
            raise ConfigError(f"{self.name}: density comes from the lamina for leaves only")

    def density_kg_m3(self) -> float:
        if self.lamina is not None:
            return self.lamina.areal_density_kg_m2 / self.lamina.model_thickness_m
        assert self.density is not None
        return self.density.value

    def _stiffness_ratio(self, ripeness: float) -> float:
        """Firmness at ``ripeness`` relative to mid ripeness (modulus and strength follow it)."""
        if self.lamina is not None:
            return self.lamina.punch_n_per_m(ripeness) / self.lamina.punch_n_per_m(0.5)
        assert self.flesh is not None
        return self.flesh.force_n(ripeness) / self.flesh.force_n(0.5)

    def modulus_pa(self, ripeness: float) -> float:
        return self.modulus.value * self._stiffness_ratio(ripeness)

    def material_for(self, ripeness: float, mass_kg: float | None = None,
                     rolling_radius_m: float | None = None) -> FoodMaterial:
        """The material of an item at ``ripeness`` in [0, 1].

        ``mass_kg`` and ``rolling_radius_m`` are needed for round items (rolling lever arm);
        without them the nominal berry (10 g, 1 cm) is used.
        """
        if not 0.0 <= ripeness <= 1.0:
            raise ConfigError(f"ripeness must be in [0, 1], got {ripeness}")
        mu_steel = self.friction_steel.value
        skin_tear = 0.0
        if self.lamina is not None:
            lam = self.lamina
            punch = lam.punch_n_per_m(ripeness)
            firmness = punch / lam.thickness_m  # equivalent stress over the lamina section
            puncture = punch * scaling.TIP_PERIMETER_M
            # Per metre of *simulated* sheet: the real lamina carries it over its own thickness.
            per_model_m = lam.thickness_m / lam.model_thickness_m
            cutting = min(scaling.cutting_n(firmness) * per_model_m, puncture)
            grip = scaling.grip_n_per_m(firmness, mu_steel) * per_model_m
            tear = scaling.tear_n_per_m(firmness) * per_model_m
            skin_tear = punch * 0.5 * scaling.SHANK_PERIMETER_M
        else:
            assert self.flesh is not None
            force = self.flesh.force_n(ripeness)
            firmness = scaling.firmness_pa(force, self.flesh.diameter_m)
            puncture = scaling.flesh_puncture_n(force, self.flesh.diameter_m)
            cutting = scaling.cutting_n(firmness)
            grip = scaling.grip_n_per_m(firmness, mu_steel)
            tear = scaling.tear_n_per_m(firmness)
            if self.skin is not None:
                f_skin = self.skin.force_n(ripeness)
                puncture = max(puncture, scaling.membrane_puncture_n(f_skin, self.skin.diameter_m))
                # The skin ring around the shank tears sideways like a membrane (perimeter law,
                # the loaded half of the shank perimeter).
                skin_tear = f_skin * 0.5 * scaling.SHANK_PERIMETER_M / (math.pi * self.skin.diameter_m)
        modulus = self.modulus_pa(ripeness)
        rolling = None
        if self.rolls:
            rolling = scaling.rolling_friction_m(mass_kg if mass_kg is not None else 0.010,
                                                 rolling_radius_m if rolling_radius_m is not None else 0.010,
                                                 modulus)
        fracture = None
        if self.fracture_stress is not None:
            fracture = self.fracture_stress.value * self._stiffness_ratio(ripeness)
        return FoodMaterial(
            density_kg_m3=self.density_kg_m3(),
            friction_plate=self.friction_plate.value,
            friction_steel=mu_steel,
            puncture_force_n=puncture,
            cutting_force_n=cutting,
            grip_n_per_m=grip,
            tear_n_per_m=tear,
            solref=scaling.solref_for(modulus),
            solimp=scaling.solimp_for(modulus),
            skin_tear_force_n=skin_tear,
            fracture_stress_pa=fracture,
            rolling_friction_m=rolling,
            firmness_pa=firmness,
        )

    def rgba(self, ripeness: float, rng: np.random.Generator) -> tuple[float, float, float, float]:
        """Colour at ``ripeness`` with a small seeded per-item variation (+-0.03 per channel)."""
        base = np.asarray(self.rgba_firm) + ripeness * (np.asarray(self.rgba_soft) - np.asarray(self.rgba_firm))
        jitter = np.concatenate([rng.uniform(-0.03, 0.03, size=3), [0.0]])
        r, g, b, a = (float(x) for x in np.clip(base + jitter, 0.0, 1.0))
        return (r, g, b, a)
