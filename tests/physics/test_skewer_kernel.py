import numpy as np

from biteband_sim.foods.base import box_part
from biteband_sim.physics.skewer_kernel import ENTRY_SETTLE_M, KEEP, RELEASED, channel_geometry


def _planes(part):
    v = part.vertices_m[part.faces]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return n[None], np.einsum("ij,ij->i", n, v[:, 0])[None], np.array([len(n)])


def _random_state(rng, n_bodies=3):
    q = rng.normal(size=(n_bodies, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    xmat = np.empty((n_bodies, 9))
    for b, (w, x, y, z) in enumerate(q):
        xmat[b] = [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                   2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                   2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]
    xpos = rng.normal(scale=0.01, size=(n_bodies, 3))
    return xpos, xmat


def _geometry(fn, inserted, entry, axis, tips_fork, xpos, xmat, planes):
    n = len(inserted)
    out = [np.zeros(n), np.zeros(n), np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)]
    released = fn(inserted, entry, axis, tips_fork, xpos[0], xmat[0].reshape(3, 3), xpos[1],
                  xmat[1].reshape(3, 3), *planes, 0.05, 2e-4, *out)
    return released, out


def _one_tine(rng, depth_m, offset_item_m=(0.0, 0.0, 0.0)):
    """A tine along the fork axis whose tip is at the item's centre + offset, ``depth_m`` past
    its entry point."""
    xpos, xmat = _random_state(rng)
    R_fork = xmat[0].reshape(3, 3)
    R_food = xmat[1].reshape(3, 3)
    axis_item = R_food.T @ R_fork[:, 2]
    tip_item = np.asarray(offset_item_m)
    tip_fork = R_fork.T @ (xpos[1] + R_food @ tip_item - xpos[0])
    entry = tip_item - depth_m * axis_item
    return xpos, xmat, entry[None], axis_item[None], tip_fork[None]


def test_the_compiled_kernel_computes_exactly_what_its_python_source_does():
    rng = np.random.default_rng(0)
    planes = _planes(box_part((0.06, 0.02, 0.015)))
    for _ in range(50):
        xpos, xmat = _random_state(rng)
        n = 4
        inserted = rng.random(n) < 0.7
        entry = rng.normal(scale=0.005, size=(n, 3))
        axis = rng.normal(size=(n, 3))
        axis /= np.linalg.norm(axis, axis=1, keepdims=True)
        tips = rng.normal(scale=0.01, size=(n, 3))
        r_jit, o_jit = _geometry(channel_geometry, inserted, entry, axis, tips, xpos, xmat, planes)
        r_py, o_py = _geometry(channel_geometry.py_func, inserted, entry, axis, tips, xpos, xmat,
                               planes)
        assert r_jit == r_py
        for x, y in zip(o_jit, o_py):
            np.testing.assert_allclose(x, y, rtol=1e-12, atol=1e-15)


def test_a_tine_inside_the_item_has_its_whole_depth_inside_and_its_tip_in_flesh():
    rng = np.random.default_rng(1)
    planes = _planes(box_part((0.06, 0.02, 0.015)))
    xpos, xmat, entry, axis, tips = _one_tine(rng, 0.004)
    # A random orientation may put the entry outside the 15 mm box; keep the tip at the centre
    # and a depth that the box's half-thickness covers in every direction.
    released, (depth, inside, tip_in, status) = _geometry(
        channel_geometry, np.array([True]), entry, axis, tips, xpos, xmat, planes)
    assert released == 0 and status[0] == KEEP
    assert abs(depth[0] - 0.004) < 1e-9
    assert abs(inside[0] - 0.004) < 1e-9
    assert tip_in[0] == 1


def test_a_tine_pulled_out_of_its_channel_is_released():
    rng = np.random.default_rng(2)
    planes = _planes(box_part((0.06, 0.02, 0.015)))
    xpos, xmat, entry, axis, tips = _one_tine(rng, -0.002)  # 2 mm behind its entry point
    released, (_, _, _, status) = _geometry(channel_geometry, np.array([True]), entry, axis,
                                            tips, xpos, xmat, planes)
    assert released == 1 and status[0] == RELEASED


def test_a_tine_whose_segment_lies_outside_the_item_is_released_once_past_the_entry_zone():
    rng = np.random.default_rng(3)
    planes = _planes(box_part((0.06, 0.02, 0.015)))
    far = (0.0, 0.05, 0.0)  # the tip 5 cm beside the item: torn out sideways
    for depth_m, expected in ((ENTRY_SETTLE_M * 0.5, KEEP), (ENTRY_SETTLE_M * 2.0, RELEASED)):
        xpos, xmat, entry, axis, tips = _one_tine(rng, depth_m, far)
        _, (_, inside, _, status) = _geometry(channel_geometry, np.array([True]), entry, axis,
                                              tips, xpos, xmat, planes)
        assert inside[0] == 0.0
        assert status[0] == expected
