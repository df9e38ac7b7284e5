"""Perception parameters: camera or ground-truth mode, sensor noise, detection error, domain."""

from __future__ import annotations

from dataclasses import dataclass

from biteband_sim.errors import ConfigError, InvalidChoice

PERCEPTION_MODES = ("camera", "ground_truth")

# Intel RealSense D415: stereo baseline 55 mm (D400 series datasheet); Intel's depth RMS error
# model sigma_z = z^2 * subpixel / (f_px * baseline) with a typical subpixel accuracy of 0.08
# ("Tuning depth cameras for best performance", Intel white paper, 2019).
D415_BASELINE_M = 0.055
D415_SUBPIXEL = 0.08


@dataclass(frozen=True)
class PerceptionConfig:
    """How an attempt perceives its item.

    Attributes:
        mode: "camera" (render, detect, localize from depth) or "ground_truth" (the item's
            true pose plus ``AttemptConfig.aim_noise_m`` / ``axis_noise_rad``; physics tests).
        width_px, height_px: rendered image size [px] (16:9, the D415's 42.5 deg fovy).
        seg_downscale: the segmentation that feeds the detection box is rendered this many
            times smaller per side.
        shadows: render shadows in the perception image (about 3x the render time).
        antialias: render with the model's 4x multisampling (about 3x the render time in
            software rendering).
        depth_noise: add D415-like depth noise, minimum range and edge dropouts.
        subpixel: stereo subpixel accuracy of the noise model [px].
        baseline_m: stereo baseline of the noise model [m].
        edge_dropout: probability that a pixel at a depth edge (jump > ``edge_jump_m``
            to its horizontal neighbour) has no reading.
        edge_jump_m: depth discontinuity counted as an edge [m].
        box_error_frac: std dev of each detection box edge's error, as a fraction of the box's
            size (RetinaNet-like localization error).
        box_margin_frac: the square crop's side is the box's longer side times (1 + this).
        min_box_px: fewer segmented item pixels than this (full resolution): not detected.
        light_scale_range: (low, high) factor on the scene lights' diffuse intensity.
        light_dir_jitter_rad: std dev of the ceiling light's direction tilt [rad].
        plate_rgb_range: (low, high) per-channel plate colour (near-white ceramic, 0..1).
        foreground_min_m: a depth point belongs to the item when it stands this much above the
            support surface around it [m].
    """

    mode: str = "camera"
    width_px: int = 640
    height_px: int = 360
    seg_downscale: int = 4
    shadows: bool = False
    antialias: bool = False
    depth_noise: bool = True
    subpixel: float = D415_SUBPIXEL
    baseline_m: float = D415_BASELINE_M
    edge_dropout: float = 0.5
    edge_jump_m: float = 0.01
    box_error_frac: float = 0.04
    box_margin_frac: float = 0.25
    min_box_px: int = 30
    light_scale_range: tuple[float, float] = (0.55, 1.0)
    light_dir_jitter_rad: float = 0.25
    plate_rgb_range: tuple[float, float] = (0.82, 0.98)
    foreground_min_m: float = 0.003

    def __post_init__(self) -> None:
        if self.mode not in PERCEPTION_MODES:
            raise InvalidChoice("perception mode", self.mode, PERCEPTION_MODES)
        if not (32 <= self.width_px <= 1280 and 18 <= self.height_px <= 720):
            raise ConfigError(f"width_px/height_px must be in [32, 1280] x [18, 720], got "
                              f"{self.width_px} x {self.height_px}")
        if self.seg_downscale not in (1, 2, 4, 8) or self.width_px % self.seg_downscale \
                or self.height_px % self.seg_downscale:
            raise ConfigError("seg_downscale must be 1, 2, 4 or 8 and divide the image size, "
                              f"got {self.seg_downscale}")
        if not (self.subpixel >= 0 and self.baseline_m > 0):
            raise ConfigError("subpixel must be >= 0 and baseline_m > 0")
        if not 0.0 <= self.edge_dropout <= 1.0 or not self.edge_jump_m > 0:
            raise ConfigError("edge_dropout must be in [0, 1] and edge_jump_m > 0")
        if not (0.0 <= self.box_error_frac <= 0.5 and 0.0 <= self.box_margin_frac <= 2.0):
            raise ConfigError("box_error_frac must be in [0, 0.5], box_margin_frac in [0, 2]")
        if self.min_box_px < 1:
            raise ConfigError(f"min_box_px must be >= 1, got {self.min_box_px}")
        lo, hi = self.light_scale_range
        if not 0.0 < lo <= hi <= 2.0:
            raise ConfigError(f"light_scale_range must satisfy 0 < low <= high <= 2, got "
                              f"{self.light_scale_range}")
        lo, hi = self.plate_rgb_range
        if not 0.0 <= lo <= hi <= 1.0:
            raise ConfigError(f"plate_rgb_range must satisfy 0 <= low <= high <= 1, got "
                              f"{self.plate_rgb_range}")
        if not 0.0 <= self.light_dir_jitter_rad <= 1.0 or not self.foreground_min_m > 0:
            raise ConfigError("light_dir_jitter_rad must be in [0, 1], foreground_min_m > 0")
