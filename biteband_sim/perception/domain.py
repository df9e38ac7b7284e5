"""Domain variation a real camera sees: lighting and plate colour, as seeded world parameters.

Applied to a compiled model at run time (``model.light_*``, ``model.vis.headlight``,
``model.geom_rgba`` / ``model.mat_rgba``), so the physics is untouched.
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


def apply_domain(model: mujoco.MjModel, domain: Domain, plate_geoms: tuple[str, ...]) -> None:
    """Set ``domain`` on ``model`` in place (call once per compiled model)."""
    model.light_diffuse[:] = model.light_diffuse * domain.light_scale
    model.light_specular[:] = model.light_specular * domain.light_scale
    if model.nlight:
        model.light_dir[0] = domain.light_dir
    hl = model.vis.headlight
    hl.diffuse[:] = np.asarray(hl.diffuse) * domain.light_scale
    hl.ambient[:] = np.asarray(hl.ambient) * domain.light_scale
    rgba = np.array([*domain.plate_rgb, 1.0])
    mats = set()
    for name in plate_geoms:
        gid = model.geom(name).id
        model.geom_rgba[gid] = rgba
        if model.geom_matid[gid] >= 0:
            mats.add(int(model.geom_matid[gid]))
    for mid in mats:
        model.mat_rgba[mid] = rgba
