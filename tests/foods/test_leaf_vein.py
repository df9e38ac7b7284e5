"""The lettuce vein: a thicker strip on a leaf piece's upper side, where tines find flesh."""

from functools import partial

import numpy as np
import pytest

from biteband_sim.errors import ConfigError
from biteband_sim.foods import geometry, shapes


def _flat_mid(u, v):
    return np.stack([(u - 0.5) * 0.03, (v - 0.5) * 0.03, 0.0 * u], -1)


def _up(u, v):
    return np.stack([0.0 * u, 0.0 * u, np.ones_like(u)], -1)


def _vertical_thickness_m(mesh, x_m: float, y_m: float) -> float:
    return geometry.vertical_chord_m(mesh.vertices, mesh.faces, x_m, y_m)


def test_the_extra_thickness_stands_on_the_top_side_only():
    bump = lambda u, v: np.where(np.abs(v - 0.5) < 0.1, 0.003, 0.0)  # noqa: E731
    sheet = geometry.thick_sheet(_flat_mid, _up, 0.0015, 2, 11, above_m=bump)
    plain = geometry.thick_sheet(_flat_mid, _up, 0.0015, 2, 11)
    assert sheet.bounds[0, 2] == pytest.approx(-0.00075)  # the underside is unchanged
    assert sheet.bounds[1, 2] == pytest.approx(0.00375)
    assert _vertical_thickness_m(sheet, 0.0, 0.0) == pytest.approx(0.0045)
    assert _vertical_thickness_m(sheet, 0.0, 0.012) == pytest.approx(0.0015)
    assert sheet.volume > plain.volume


def test_a_negative_extra_thickness_is_refused():
    with pytest.raises(ConfigError, match="above_m"):
        geometry.thick_sheet(_flat_mid, _up, 0.0015, 2, 5, above_m=lambda u, v: -0.001 + 0.0 * u)


@pytest.mark.parametrize("total_m", [0.002, 0.0035, 0.005])
def test_a_lettuce_piece_is_as_thick_as_its_vein_on_the_vein_and_a_sheet_beside_it(total_m):
    rng = np.random.default_rng(3)
    leaf = geometry.to_item_frame(shapes.lettuce_leaf(rng, vein_m=(total_m, total_m),
                                                      vein_offset_share=0.0))
    # In the item frame x runs along the piece (the vein's direction): the vein crosses y = 0.
    along = [_vertical_thickness_m(leaf, x, 0.0) for x in (-0.008, 0.0, 0.008)]
    np.testing.assert_allclose(along, total_m, rtol=0.03)
    assert _vertical_thickness_m(leaf, 0.0, 0.009) == pytest.approx(0.0015, rel=0.05)


def test_lettuce_pieces_draw_their_vein_over_the_range_and_kale_and_spinach_have_none():
    thick = []
    for seed in range(40):
        mesh = shapes.lettuce_leaf(np.random.default_rng(seed))
        thick.append(max(_vertical_thickness_m(mesh, 0.0, y) for y in np.linspace(-0.008, 0.008, 33)))
    lo, hi = shapes.LETTUCE_VEIN_M
    assert min(thick) >= lo * 0.97 and max(thick) <= hi * 1.03
    assert max(thick) > 0.8 * hi and min(thick) < lo + 0.3 * (hi - lo)
    for leaf in (shapes.kale_leaf, shapes.spinach_leaf):
        mesh = leaf(np.random.default_rng(0))
        chords = [_vertical_thickness_m(mesh, 0.0, y) for y in np.linspace(-0.008, 0.008, 9)]
        assert max(chords) < 0.0025


@pytest.mark.parametrize("seed", range(12))
def test_a_veined_piece_rests_on_its_underside(seed):
    # The vein moves the centre of mass off the middle strip of the cup's faceted underside.
    mesh = geometry.to_item_frame(partial(shapes.lettuce_leaf, vein_m=(0.005, 0.005))(
        np.random.default_rng(seed)))
    assert np.ptp(mesh.vertices[:, 2]) < 0.008
