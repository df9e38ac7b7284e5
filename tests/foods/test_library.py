import numpy as np
import pytest
import trimesh

from biteband_sim.errors import InvalidChoice
from biteband_sim.foods import FOOD_NAMES, FOOD_TYPES, get_food
from biteband_sim.foods.geometry import max_plane_violation_m
from biteband_sim.foods.library import N_SHAPE_VARIANTS, LibraryFood

EXPECTED = ("apple", "banana", "bell_pepper", "broccoli", "cantaloupe", "carrot", "cauliflower",
            "celery", "cherry_tomato", "grape", "honeydew", "kale", "kiwi", "lettuce", "pineapple",
            "red_grape", "spinach", "strawberry")
SEEDS = (0, 1)
# The concave types (florets, strips, celery, leaves) run coacd on this session's cold private
# cache (conftest.py), seconds per type: their cases are in the slow set.
each_food = pytest.mark.parametrize("name", [
    pytest.param(name, marks=pytest.mark.slow) if get_food(name).spec.concave else name
    for name in EXPECTED])


def items(name):
    return [get_food(name).sample(np.random.default_rng(s)) for s in SEEDS]


def test_the_library_has_the_eighteen_names_in_order():
    assert FOOD_NAMES == EXPECTED


def test_an_unknown_food_names_the_valid_ones():
    with pytest.raises(InvalidChoice, match="valid: apple, banana"):
        get_food("durian")


@each_food
def test_mass_is_density_times_part_volume_and_matches_the_mesh(name):
    for item in items(name):
        parts_volume = sum(p.volume_m3 for p in item.parts)
        assert item.mass_kg == pytest.approx(item.material.density_kg_m3 * parts_volume, rel=1e-12)
        mesh_volume = trimesh.Trimesh(item.visual.vertices_m, item.visual.faces).volume
        assert parts_volume == pytest.approx(mesh_volume, rel=0.05)


@each_food
def test_every_part_is_closed_outward_and_convex_with_modest_size(name):
    for item in items(name):
        assert 1 <= len(item.parts) <= 8
        for part in item.parts:
            assert len(part.vertices_m) <= 60
            mesh = trimesh.Trimesh(part.vertices_m, part.faces, process=False)
            assert mesh.is_watertight and mesh.is_winding_consistent
            assert part.volume_m3 > 0.0  # outward faces give a positive divergence volume
            assert max_plane_violation_m(part) <= 1e-9  # every vertex behind every face plane


def _winding_number(mesh, pts):
    """Generalised winding number (Jacobson et al. 2013): ~1 inside a closed mesh, ~0 outside."""
    tri = mesh.vertices[mesh.faces][None] - pts[:, None, None, :]  # (p, f, 3, 3)
    a, b, c = tri[..., 0, :], tri[..., 1, :], tri[..., 2, :]
    la, lb, lc = (np.linalg.norm(x, axis=-1) for x in (a, b, c))
    num = np.einsum("pfi,pfi->pf", a, np.cross(b, c))
    den = (la * lb * lc + np.einsum("pfi,pfi->pf", a, b) * lc + np.einsum("pfi,pfi->pf", b, c) * la
           + np.einsum("pfi,pfi->pf", c, a) * lb)
    return (2.0 * np.arctan2(num, den)).sum(axis=1) / (4.0 * np.pi)


@pytest.mark.slow
@each_food
def test_the_parts_cover_the_mesh(name):
    rng = np.random.default_rng(7)
    for item in items(name):
        mesh = trimesh.Trimesh(item.visual.vertices_m, item.visual.faces)
        lo, hi = mesh.bounds
        pts = rng.uniform(lo, hi, size=(3000, 3))
        pts = pts[_winding_number(mesh, pts) > 0.5][:1500]
        assert len(pts) > 100
        inside_any = np.zeros(len(pts), dtype=bool)
        for part in item.parts:
            v = part.vertices_m[part.faces]
            n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
            n /= np.linalg.norm(n, axis=1, keepdims=True)
            d = np.einsum("ij,ij->i", n, v[:, 0])
            inside_any |= np.all(pts @ n.T <= d + 1e-6, axis=1)
        assert inside_any.mean() >= 0.95


@each_food
def test_items_are_bite_sized_and_in_the_item_frame(name):
    for item in items(name):
        ext = np.sort(item.extents_m)
        assert np.all(ext <= np.array([0.04, 0.04, 0.07]) + 1e-9), ext
        v = np.concatenate([p.vertices_m for p in item.parts])
        centre = 0.5 * (v.min(axis=0) + v.max(axis=0))
        assert np.allclose(centre, 0.0, atol=2e-3)  # origin at the geometric centre
        assert item.pos_m[2] == pytest.approx(-v[:, 2].min())
        assert item.extents_m[0] >= 0.9 * item.extents_m[1]  # x along the major axis


@pytest.mark.slow
@each_food
def test_the_same_seed_gives_the_same_item_bit_for_bit(name):
    a = get_food(name).sample(np.random.default_rng(11))
    b = LibraryFood(get_food(name).spec).sample(np.random.default_rng(11))  # fresh memo
    assert len(a.parts) == len(b.parts)
    for p, q in zip(a.parts, b.parts):
        assert p.vertices_m.tobytes() == q.vertices_m.tobytes()
        assert p.faces.tobytes() == q.faces.tobytes()
    assert a.material == b.material and a.rgba == b.rgba and a.yaw_rad == b.yaw_rad
    assert a.pos_m.tobytes() == b.pos_m.tobytes()


@each_food
def test_different_seeds_give_different_items(name):
    a, b = items(name)
    assert a.mass_kg != b.mass_kg and a.material != b.material and a.rgba != b.rgba


@pytest.mark.slow  # coacd on a cold cache, every concave type
def test_concave_types_draw_from_a_bounded_pool_of_shapes():
    for name, t in FOOD_TYPES.items():
        if t.spec.concave:
            t.sample(np.random.default_rng(0))
            assert set(t._variants) <= set(range(N_SHAPE_VARIANTS))


@each_food
def test_every_material_field_is_physical(name):
    m = get_food(name).sample(np.random.default_rng(3)).material
    assert 0.0 < m.cutting_force_n <= m.puncture_force_n
    assert m.solref[0] >= 0.004  # >= 2 physics steps: stable at dt = 2 ms
    assert (m.rolling_friction_m is not None) == (name in {"grape", "red_grape", "cherry_tomato"})
    assert (m.fracture_stress_pa is not None) == (name in {"apple", "carrot", "celery", "cauliflower"})


def test_the_apple_at_mid_ripeness_keeps_the_attempt_issue_values():
    from biteband_sim.foods.apple import APPLE_MATERIAL as m
    from biteband_sim.foods.scaling import GRIP_CALIBRATION

    assert m.puncture_force_n == pytest.approx(2.2, abs=0.01)
    assert m.cutting_force_n == pytest.approx(0.8, abs=0.01)
    # The grip is the one anchor recalibrated against the real trials (foods/scaling.py).
    assert GRIP_CALIBRATION == 0.4
    assert m.grip_n_per_m == pytest.approx(GRIP_CALIBRATION * 45.0, abs=0.5)
    assert m.tear_n_per_m == pytest.approx(300.0, abs=3.0)
    assert (m.density_kg_m3, m.friction_plate, m.friction_steel) == (840.0, 0.35, 0.25)
    assert m.solref == (0.004, 1.0) and m.solimp == (0.95, 0.99, 0.001, 0.5, 2.0)


def test_riper_items_are_softer():
    spec = get_food("banana").spec
    firm, soft = spec.material_for(0.0), spec.material_for(1.0)
    assert soft.puncture_force_n < firm.puncture_force_n and soft.grip_n_per_m < firm.grip_n_per_m
    assert soft.solref[0] > firm.solref[0]


def test_split_force_scales_with_the_ligament_the_tine_row_opens():
    item = get_food("carrot").sample(np.random.default_rng(0))
    along = item.split_force_n(np.array([1.0, 0.0, 0.0]))  # row along the stick: long ligament
    across = item.split_force_n(np.array([0.0, 1.0, 0.0]))
    ext = item.extents_m
    assert along > across > 0.0
    assert item.ligament_area_m2(np.array([0.0, 1.0, 0.0])) <= ext[1] * ext[2]
    assert get_food("banana").sample(np.random.default_rng(0)).split_force_n(np.array([1.0, 0, 0])) is None
