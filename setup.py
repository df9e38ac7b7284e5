"""Build hooks (the project's metadata is in pyproject.toml).

* Ship the repository's top-level ``assets/`` folder (the scene's MJCF, READMEs and pictures)
  inside the package, as ``biteband_sim/assets``, where ``biteband_sim.scene.assets`` finds it
  in an installed wheel. A source checkout or an editable install reads ``assets/`` in place.
* Compile the per-step hot loop (``biteband_sim/physics/csrc``, C99) against the MuJoCo the
  build environment has (the wheel ships its headers and ``libmujoco``): the extension
  ``biteband_sim.physics._hot_loop``, loaded with ctypes by ``biteband_sim/physics/hot_loop.py``
  after ``import mujoco`` has loaded that same library.
"""

import shutil
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_py import build_py

CSRC = Path("biteband_sim") / "physics" / "csrc"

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


def hot_loop_extension() -> Extension:
    """The hot loop as an extension module built with the package (no Python API inside)."""
    import mujoco  # a build requirement (pyproject.toml), the same version as at run time

    root = Path(mujoco.__file__).parent
    libs = sorted(root.glob("libmujoco.so*")) + sorted(root.glob("libmujoco*.dylib"))
    if not libs:
        raise RuntimeError(f"no libmujoco next to {mujoco.__file__}")
    return Extension(
        "biteband_sim.physics._hot_loop",
        sources=[str(p) for p in sorted(CSRC.glob("*.c"))],
        depends=[str(p) for p in sorted(CSRC.glob("*.h"))],
        include_dirs=[str(root / "include")],
        extra_compile_args=["-std=c11", "-O2", "-ffp-contract=off"],
        extra_link_args=[str(libs[0])],
    )


setup(cmdclass={"build_py": BuildPyWithAssets}, ext_modules=[hot_loop_extension()])
