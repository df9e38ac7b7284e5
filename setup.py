"""Build hook (the project's metadata is in pyproject.toml): ship the repository's top-level
``assets/`` folder (the scene's MJCF, READMEs and pictures) inside the package, as
``biteband_sim/assets``, where ``biteband_sim.scene.assets`` finds it in an installed wheel. A
source checkout or an editable install reads ``assets/`` in place."""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ASSET_PATTERNS = ("*.xml", "*.md", "*.png")


class BuildPyWithAssets(build_py):
    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads assets/ in place
        source = Path(__file__).resolve().parent / "assets"
        target = Path(self.build_lib) / "biteband_sim" / "assets"
        for pattern in ASSET_PATTERNS:
            for path in source.rglob(pattern):
                out = target / path.relative_to(source)
                out.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(path, out)


setup(cmdclass={"build_py": BuildPyWithAssets})
