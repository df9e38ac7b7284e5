"""The MJCF under assets/: each file compiles and steps without a MuJoCo warning, and the Python
constants that mirror it (tool offset, tines, camera, plate) say what the XML says."""

import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest

from biteband_sim.scene import camera, collision, environment, fork
from biteband_sim.scene.assets import FORQUE_XML, SCENE_XML, asset_path, assets_dir
from biteband_sim.scene.compose import PHYSICS_TIMESTEP_S

ALL_XML = sorted(assets_dir().rglob("*.xml"))


def _floats(element: ET.Element, attribute: str) -> tuple[float, ...]:
    return tuple(float(x) for x in element.get(attribute).split())


def _named(root: ET.Element, tag: str, name: str) -> ET.Element:
    found = [e for e in root.iter(tag) if e.get("name") == name]
    assert len(found) == 1, (tag, name)
    return found[0]


@pytest.fixture(scope="module")
def forque():
    return ET.parse(asset_path(FORQUE_XML)).getroot()


@pytest.fixture(scope="module")
def scene():
    return ET.parse(asset_path(SCENE_XML)).getroot()


def test_the_assets_folder_holds_the_scene_and_the_forque_each_with_a_readme_and_a_picture():
    names = {p.relative_to(assets_dir()).as_posix() for p in ALL_XML}
    assert {SCENE_XML, FORQUE_XML} <= names
    for folder in (assets_dir(), asset_path(FORQUE_XML).parent):
        assert (folder / "README.md").is_file()
        assert list(folder.glob("*.png")), folder


@pytest.mark.parametrize("path", ALL_XML, ids=lambda p: p.name)
def test_every_asset_compiles_and_steps_without_a_mujoco_warning(path: Path):
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    for _ in range(200):
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning), [
        (mujoco.mjtWarning(i).name, w.number) for i, w in enumerate(data.warning) if w.number]


def test_the_tool_site_sits_at_tool_z_the_centre_of_the_tine_tips(forque):
    assert _floats(_named(forque, "site", "tool"), "pos") == (0.0, 0.0, fork.TOOL_Z_M)
    assert fork.TOOL_Z_M == fork.TINES_Z0_M + fork.TINE_SHANK_LENGTH_M + fork.TINE_TIP_LENGTH_M


def test_the_tines_have_the_modelled_cross_section_length_and_spacing(forque):
    half = (0.5 * fork.TINE_WIDTH_M, 0.5 * fork.TINE_THICKNESS_M, 0.5 * fork.TINE_SHANK_LENGTH_M)
    xs = fork.tine_offsets_x_m()
    assert np.allclose(np.diff(xs), fork.TINE_SPACING_M, rtol=0, atol=1e-15)
    for i, (shank_name, tip_name) in enumerate(fork.TINE_GEOMS):
        shank, tip = _named(forque, "geom", shank_name), _named(forque, "geom", tip_name)
        assert _floats(shank, "size") == half
        assert _floats(shank, "pos") == (xs[i], 0.0, fork.TINES_Z0_M + half[2])
        assert _floats(tip, "pos") == (xs[i], 0.0, fork.TINES_Z0_M + fork.TINE_SHANK_LENGTH_M)
        assert shank.get("class") == tip.get("class") == f"tine{i}"


def test_the_tip_mesh_tapers_from_the_shank_section_to_the_tip_square(forque):
    verts = np.array(_floats(_named(forque, "mesh", "tine_tip"), "vertex")).reshape(-1, 3)
    a, b, t = 0.5 * fork.TINE_WIDTH_M, 0.5 * fork.TINE_THICKNESS_M, 0.5 * fork.TINE_TIP_SIZE_M
    base = np.array([[-a, -b, 0.0], [a, -b, 0.0], [a, b, 0.0], [-a, b, 0.0]])
    tip = np.array([[-t, -t, 1.0], [t, -t, 1.0], [t, t, 1.0], [-t, t, 1.0]]) * [1, 1, fork.TINE_TIP_LENGTH_M]
    assert np.array_equal(verts, np.concatenate([base, tip]))


def test_the_compiled_forque_has_the_collision_masks_and_masses_of_the_code():
    model = mujoco.MjModel.from_xml_path(str(asset_path(FORQUE_XML)))
    for i, tine in enumerate(fork.TINE_GEOMS):
        for name in tine:
            g = model.geom(name)
            assert (int(g.contype[0]), int(g.conaffinity[0])) == collision.tine_masks(i)
            assert g.friction[0] == fork.STEEL_FRICTION and g.priority[0] == 1
    for name in ("nano25", "holder", "handle", "head"):
        g = model.geom(name)
        assert (int(g.contype[0]), int(g.conaffinity[0])) == collision.FORK_BODY_MASKS
    assert model.geom("nano25").size[:2].tolist() == [fork.NANO25_RADIUS_M,
                                                       0.5 * fork.NANO25_HEIGHT_M]
    assert model.body("ft_mount").mass[0] == pytest.approx(fork.NANO25_MASS_KG, abs=1e-12)
    # The steel density gives the handle, head and (box-shaped) tines the fork's mass.
    volume = (fork.TINE_WIDTH_M * fork.TINE_THICKNESS_M * fork.TINE_LENGTH_M * fork.N_TINES
              + fork.HANDLE_WIDTH_M * fork.HANDLE_THICKNESS_M * fork.HANDLE_LENGTH_M
              + fork.HEAD_WIDTH_M * fork.HANDLE_THICKNESS_M * fork.HEAD_LENGTH_M)
    steel = ET.parse(asset_path(FORQUE_XML)).getroot()
    density = {e.get("class"): e for e in steel.iter("default")}["steel"].find("geom")
    assert float(density.get("density")) == fork.FORK_MASS_KG / volume
    sensors = {model.sensor(i).name: model.sensor(i) for i in range(model.nsensor)}
    assert {"ft_force", "ft_torque"} == set(sensors)
    assert all(model.sensor_objid[s.id] == model.site("ft").id for s in sensors.values())


def test_the_wrist_camera_has_the_d415_field_of_view_and_the_documented_pose(forque):
    cam = _named(forque, "camera", "wrist_rgbd")
    assert float(cam.get("fovy")) == camera.D415_FOVY_DEG
    assert _floats(cam, "pos") == camera.CAMERA_POS_IN_FORK_M
    assert _floats(cam, "xyaxes") == camera.camera_xyaxes()
    # The intrinsics the perception uses follow from that field of view (square pixels).
    model = mujoco.MjModel.from_xml_path(str(asset_path(FORQUE_XML)))
    k = camera.d415_intrinsics()
    fovy = model.cam_fovy[model.camera("wrist_rgbd").id]
    assert k.fy_px == pytest.approx(0.5 * k.height_px / np.tan(np.deg2rad(0.5 * fovy)), rel=1e-12)


def test_the_plate_surface_and_centre_are_those_of_the_code(scene):
    plate = _named(scene, "body", environment.PLATE_BODY)
    well = np.array(_floats(_named(scene, "mesh", "plate_well"), "vertex")).reshape(-1, 3)
    x, y, z = _floats(plate, "pos")
    assert (x, y) == environment.PLATE_CENTRE_XY_M
    assert z + well[:, 2].max() == environment.PLATE_SURFACE_Z_M
    assert well[:, 2].max() == environment.PLATE_BASE_THICKNESS_M
    mat = _named(scene, "geom", "mat")
    assert _floats(mat, "size") == tuple(0.5 * s for s in environment.MAT_SIZE_M)
    assert z == environment.MAT_SIZE_M[2]


def test_the_well_is_the_regular_prism_whose_sides_touch_the_well_radius(scene):
    verts = np.array(_floats(_named(scene, "mesh", "plate_well"), "vertex")).reshape(-1, 3)
    n = environment.PLATE_WELL_SIDES
    r = environment.PLATE_WELL_RADIUS_M / np.cos(np.pi / n)
    phi = 2.0 * np.pi * (np.arange(n) + 0.5) / n
    ring = np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)
    expected = np.concatenate([np.column_stack([ring, np.zeros(n)]),
                               np.column_stack([ring, np.full(n, environment.PLATE_BASE_THICKNESS_M)])])
    assert np.array_equal(verts, expected)


def test_the_rim_segments_are_tilted_by_the_rim_slope_and_tangent_to_the_well(scene):
    slope, width = environment.PLATE_RIM_SLOPE_RAD, environment.PLATE_RIM_WIDTH_M
    radius, k_n = environment.PLATE_WELL_RADIUS_M, environment.PLATE_RIM_SEGMENTS
    thickness = environment.PLATE_RIM_THICKNESS_M
    rims = {e.get("class"): e for e in scene.iter("default")}["plate_rim"].find("geom")
    seg_len = 2 * np.pi * (radius + 0.5 * width) / k_n
    assert _floats(rims, "size") == (0.5 * width, 0.5 * seg_len * 1.02, 0.5 * thickness)
    for k in range(k_n):
        geom = _named(scene, "geom", f"plate_rim{k}")
        phi = 2 * np.pi * k / k_n
        r = radius + 0.5 * width * np.cos(slope)
        z = environment.PLATE_BASE_THICKNESS_M + 0.5 * width * np.sin(slope) - 0.5 * thickness
        c, s = np.cos(phi), np.sin(phi)
        assert _floats(geom, "pos") == (r * c, r * s, z)
        x_axis = np.cos(slope) * np.array([c, s, 0.0]) + np.sin(slope) * np.array([0, 0, 1.0])
        tangent = np.array([-s, c, 0.0])
        rot = np.stack([x_axis, tangent, np.cross(x_axis, tangent)], axis=1)
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, rot.ravel())
        assert _floats(geom, "quat") == tuple(quat)


def test_the_static_scene_has_the_code_s_names_masks_and_timestep():
    model = mujoco.MjModel.from_xml_path(str(asset_path(SCENE_XML)))
    assert model.opt.timestep == PHYSICS_TIMESTEP_S
    for name in environment.SUPPORT_GEOMS:
        g = model.geom(name)
        assert (int(g.contype[0]), int(g.conaffinity[0])) == collision.ENV_MASKS
    for name in environment.PLATE_GEOMS:
        assert model.geom(name).friction[0] == environment.PLATE_FRICTION
    table = model.geom("table")
    assert table.size.tolist() == [0.5 * s for s in environment.TABLE_SIZE_M]
    assert table.pos[2] + table.size[2] == 0.0  # the table top is z = 0
    assert model.geom("floor").pos[2] == -environment.TABLE_HEIGHT_M
    assert model.body("arm_mount").pos.tolist() == [0.0, 0.0, 0.0]
