"""The visual domain goes into the scene's spec before compiling, with the compiled values that
scaling a compiled model gives (float32 arithmetic), to the bit."""

import numpy as np

from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.perception.domain import apply_domain, sample_domain
from biteband_sim.scene.compose import compose_scene


def _scaled_after_compiling(model, domain, plate_geoms):
    """What the simulator did before the domain went into the spec."""
    model.light_diffuse[:] = model.light_diffuse * domain.light_scale
    model.light_specular[:] = model.light_specular * domain.light_scale
    model.light_dir[0] = domain.light_dir
    hl = model.vis.headlight
    hl.diffuse[:] = np.asarray(hl.diffuse) * domain.light_scale
    hl.ambient[:] = np.asarray(hl.ambient) * domain.light_scale
    rgba = np.array([*domain.plate_rgb, 1.0])
    for name in plate_geoms:
        gid = model.geom(name).id
        model.geom_rgba[gid] = rgba
        model.mat_rgba[model.geom_matid[gid]] = rgba


def test_the_domain_written_into_the_spec_compiles_to_the_values_of_scaling_the_model():
    rng = np.random.default_rng(7)
    for _ in range(20):
        domain = sample_domain(rng, PerceptionConfig())
        composed = compose_scene(None)
        names = composed.names
        reference = compose_scene(None).compile().model
        _scaled_after_compiling(reference, domain, names.plate_geoms)
        apply_domain(composed.spec, domain, names.plate_geoms)
        model = composed.compile().model
        for attr in ("light_diffuse", "light_specular", "light_dir", "geom_rgba", "mat_rgba"):
            assert getattr(model, attr).tobytes() == getattr(reference, attr).tobytes(), attr
        for attr in ("diffuse", "ambient", "specular"):
            assert (np.asarray(getattr(model.vis.headlight, attr)).tobytes()
                    == np.asarray(getattr(reference.vis.headlight, attr)).tobytes()), attr


def test_a_domain_changes_only_the_lights_and_the_plate():
    composed = compose_scene(None)
    plain = compose_scene(None).compile().model
    domain = sample_domain(np.random.default_rng(0), PerceptionConfig())
    apply_domain(composed.spec, domain, composed.names.plate_geoms)
    model = composed.compile().model
    for attr in ("geom_size", "geom_friction", "body_mass", "body_pos", "actuator_gainprm"):
        assert getattr(model, attr).tobytes() == getattr(plain, attr).tobytes(), attr
    assert model.light_diffuse.tobytes() != plain.light_diffuse.tobytes()
