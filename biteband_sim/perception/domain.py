"""Domain variation a real camera sees: lighting and plate colour, as seeded world parameters.

Written into a scene's spec before it is compiled (its lights, the headlight, the plate's geoms
and material); the physics is untouched.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from biteband_sim.perception.config import PerceptionConfig


@dataclass(frozen=True)
class Domain:
    """One draw of the visual domain.

    Attributes:
        light_scale: factor on every light's diffuse intensity (and the headlight's).
        light_dir: (3,) unit direction of the ceiling (first, spot) light, tilted from straight
            down.
        plate_rgb: (3,) plate colour 0..1.
    """

    light_scale: float
    light_dir: tuple[float, float, float]
    plate_rgb: tuple[float, float, float]


def sample_domain(rng: np.random.Generator, config: PerceptionConfig) -> Domain:
    """Draw lighting and plate colour from ``rng`` within ``config``'s ranges."""
    scale = float(rng.uniform(*config.light_scale_range))
    tilt = abs(float(rng.normal(0.0, config.light_dir_jitter_rad)))
    azimuth = float(rng.uniform(0.0, 2.0 * np.pi))
    direction = (np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), -np.cos(tilt))
    # Ceramic whites differ mostly in brightness, a little in warmth.
    base = float(rng.uniform(*config.plate_rgb_range))
    tint = rng.normal(0.0, 0.01, 3)
    rgb = tuple(float(np.clip(base + t, 0.0, 1.0)) for t in tint)
    return Domain(scale, tuple(float(v) for v in direction), rgb)  # type: ignore[arg-type]


def apply_domain(spec: mujoco.MjSpec, domain: Domain, plate_geoms: tuple[str, ...]) -> None:
    """Write ``domain`` into ``spec`` (a composed scene, before it is compiled; once per spec).

    Light intensities are scaled in float32, the precision the compiled model stores them in
    (``float32 array * float``), so the compiled values are those of scaling a compiled model.
    """
    for light in spec.lights:
        light.diffuse = (np.asarray(light.diffuse, dtype=np.float32) * domain.light_scale).tolist()
        light.specular = (np.asarray(light.specular, dtype=np.float32)
                          * domain.light_scale).tolist()
    if spec.lights:
        spec.lights[0].dir = list(domain.light_dir)
    hl = spec.visual.headlight
    hl.diffuse = (np.asarray(hl.diffuse, dtype=np.float32) * domain.light_scale).tolist()
    hl.ambient = (np.asarray(hl.ambient, dtype=np.float32) * domain.light_scale).tolist()
    rgba = [*domain.plate_rgb, 1.0]
    materials = set()
    for name in plate_geoms:
        geom = spec.geom(name)
        geom.rgba = rgba
        if geom.material:
            materials.add(geom.material)
    for name in sorted(materials):
        spec.material(name).rgba = rgba
