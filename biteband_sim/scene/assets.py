"""Where the static scene's MJCF lives: the repository's top-level ``assets/`` folder.

``assets/scene.xml`` (table, mat, plate, lights, floor) and ``assets/forque/forque.xml``
(holder, Nano25, fork, wrist camera). A source checkout or an editable install reads them from
the repository; a built wheel carries them inside the package as ``biteband_sim/assets``
(``pyproject.toml`` maps the folder there).
"""

from __future__ import annotations

from pathlib import Path

from biteband_sim.errors import BitebandError

SCENE_XML = "scene.xml"
FORQUE_XML = "forque/forque.xml"
_PACKAGE = Path(__file__).resolve().parent.parent


def assets_dir() -> Path:
    """The folder holding ``scene.xml`` and ``forque/``.

    Raises:
        BitebandError: neither the packaged copy nor the repository's folder is there.
    """
    for candidate in (_PACKAGE / "assets", _PACKAGE.parent / "assets"):
        if (candidate / SCENE_XML).is_file():
            return candidate
    raise BitebandError(f"the scene's MJCF assets are missing: no {SCENE_XML} in "
                        f"{_PACKAGE / 'assets'} or {_PACKAGE.parent / 'assets'}")


def asset_path(relative: str) -> Path:
    """``relative`` (e.g. ``FORQUE_XML``) inside ``assets_dir()``."""
    return assets_dir() / relative


__all__ = ["FORQUE_XML", "SCENE_XML", "asset_path", "assets_dir"]
