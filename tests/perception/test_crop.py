import numpy as np

from biteband_sim.perception.crop import crop_window, resample_nearest, resample_rgb, sample_grid


def test_the_window_is_square_centred_on_the_box_with_the_margin():
    x0, y0, side = crop_window((100, 50, 140, 70), 0.25)
    assert side == 50.0
    assert (x0 + 0.5 * side, y0 + 0.5 * side) == (120.0, 60.0)


def test_an_exact_two_to_one_downsample_reads_the_right_pixels():
    img = np.arange(100 * 100, dtype=np.float32).reshape(100, 100)
    xs, ys = sample_grid((0.0, 0.0, 100.0), 50)
    out = resample_nearest(img, xs, ys)
    assert out.shape == (50, 50)
    # crop pixel (i, j) covers image pixels [2j, 2j + 2): its centre is at 2j + 0.5 -> 2j or 2j+1
    assert abs(out[10, 10] - img[20, 20]) <= 101


def test_outside_the_image_reads_as_zero():
    rgb = np.full((20, 20, 3), 200, np.uint8)
    xs, ys = sample_grid((-20.0, 0.0, 40.0), 40)
    out = resample_rgb(rgb, xs, ys)
    # The square window reaches 20 px left of and 20 px below the image.
    assert np.all(out[:, :19] == 0) and np.all(out[20:] == 0)
    assert np.all(out[:20, 21:] == 200)


def test_bilinear_rgb_keeps_a_linear_ramp_linear():
    ramp = np.tile(np.arange(0, 200, 2, dtype=np.uint8)[None, :, None], (10, 1, 3))
    xs = np.array([10.0, 10.5, 11.0])
    ys = np.array([5.0])
    out = resample_rgb(ramp, xs, ys)
    assert out[0, :, 0].tolist() == [20, 21, 22]
