import mujoco
import numpy as np
import pytest

from biteband_sim.perception import render
from biteband_sim.perception.render import WristRGBDRenderer
from biteband_sim.runner.simulator import Simulator
from biteband_sim.scene.background import BACKGROUNDS

pytestmark = pytest.mark.slow  # builds Simulators and renders


@pytest.mark.parametrize("background", BACKGROUNDS)
def test_the_wrist_scene_holds_every_geom_and_renders_as_a_roomy_one_does(background,
                                                                          monkeypatch):
    sim = Simulator("broccoli", 4, background=background)  # a many-part item
    sim.move_to_view_pose()
    mujoco.mj_forward(sim.model, sim.data)
    camera = sim.scene.names.camera
    sized = WristRGBDRenderer(sim.model, camera, 320, 180)
    frame = sized.render(sim.data)
    assert sized._scene.ngeom < sized._scene.maxgeom  # nothing was dropped
    monkeypatch.setattr(render, "scene_capacity", lambda model: 2000)
    roomy = WristRGBDRenderer(sim.model, camera, 320, 180)
    reference = roomy.render(sim.data)
    assert roomy._scene.maxgeom == 2000
    np.testing.assert_array_equal(frame.rgb, reference.rgb)
    np.testing.assert_array_equal(frame.depth_m, reference.depth_m)
    np.testing.assert_array_equal(frame.segment_geom, reference.segment_geom)
    sized.close()
    roomy.close()


def test_a_buffer_fitted_to_the_image_renders_the_pixels_of_the_models_buffer(monkeypatch):
    sim = Simulator("apple", 1)
    sim.move_to_view_pose()
    mujoco.mj_forward(sim.model, sim.data)
    camera = sim.scene.names.camera
    fitted = WristRGBDRenderer(sim.model, camera, 640, 360)
    frame = fitted.render(sim.data)
    monkeypatch.setattr(render, "FIT_OFFSCREEN_BUFFER", False)
    full = WristRGBDRenderer(sim.model, camera, 640, 360)
    reference = full.render(sim.data)
    assert (sim.model.vis.global_.offwidth, sim.model.vis.quality.shadowsize) == (1280, 2048)
    np.testing.assert_array_equal(frame.rgb, reference.rgb)
    np.testing.assert_array_equal(frame.depth_m, reference.depth_m)
    np.testing.assert_array_equal(frame.segment_geom, reference.segment_geom)
    fitted.close()
    full.close()
