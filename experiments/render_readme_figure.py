"""Render the README picture: the scene mid-attempt (fork in the food) and the wrist view.

Usage: MUJOCO_GL=egl python experiments/render_readme_figure.py --out docs/img/scene.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import mujoco
import numpy as np

from biteband_sim.actions import parse_action
from biteband_sim.atomic import atomic_write
from biteband_sim.primitives.types import Phase
from biteband_sim.runner.simulator import Simulator
from biteband_sim.seed import seed_arg


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("docs/img/scene.png"))
    parser.add_argument("--seed", type=seed_arg, default=0)
    args = parser.parse_args(argv)
    from PIL import Image

    sim = Simulator("apple", args.seed)
    frames: dict[str, np.ndarray] = {}

    class Grab:
        """A recorder stand-in that keeps one frame from the skewer phase."""

        def log_step(self, data, wrench, phase):  # noqa: ANN001
            if phase == Phase.SKEWER.value and "scene" not in frames:
                frames["scene"] = render_scene(sim.model, data)
                frames["wrist"] = self._last_wrist

        def log_images(self, time_s, rgb, depth_m, **kw):  # noqa: ANN001
            self._last_wrist = rgb

        def log_outcome(self, time_s, result):  # noqa: ANN001
            pass

    sim.attempt(parse_action("VS-90"), recorder=Grab())
    scene, wrist = frames["scene"], frames["wrist"]
    h = scene.shape[0]
    w = int(wrist.shape[1] * h / wrist.shape[0])
    wrist_img = np.asarray(Image.fromarray(wrist).resize((w, h)))
    canvas = np.concatenate([scene, wrist_img], axis=1)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(args.out, "wb") as handle:
        Image.fromarray(canvas).save(handle, format="PNG")
    print(f"wrote {args.out}")
    return 0


def render_scene(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    renderer = mujoco.Renderer(model, 360, 480)
    cam = mujoco.MjvCamera()
    cam.lookat[:] = [0.40, 0.0, 0.05]
    cam.distance = 0.55
    cam.azimuth = 150
    cam.elevation = -22
    renderer.update_scene(data, camera=cam)
    return renderer.render().copy()


if __name__ == "__main__":
    raise SystemExit(main())
