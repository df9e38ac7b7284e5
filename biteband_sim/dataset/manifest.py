"""``manifest.json``: what identifies a data set (format, seed, attempt configuration).

The manifest is written once, when a collection creates the directory: every later
``collect`` into the same directory must agree with it (same seed, same AttemptConfig, same
``--all-actions``), so appended rows come from the same experiment. It also records the code
that collected it (``code``: package version and source hash, ``biteband_sim.code_version``);
a ``collect`` by other code is refused unless ``--resume-any-code``, the one case where the
manifest is rewritten (``code`` becomes the new code, the old one is added to
``resumed_from_code``).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from biteband_sim.atomic import atomic_write
from biteband_sim.bandit.errors import DatasetError
from biteband_sim.dataset.layout import FORMAT_NAME, FORMAT_VERSION, manifest_path
from biteband_sim.dataset.names import CROP_SIZE_PX


def config_hash(attempt_config: dict[str, Any]) -> str:
    """First 16 hex digits of the SHA-256 of the canonical JSON of an AttemptConfig dict."""
    text = json.dumps(attempt_config, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class Manifest:
    """The identity of a data set.

    Attributes:
        seed: the collection seed every work unit's seed is derived from.
        attempt_config: ``dataclasses.asdict(AttemptConfig)`` of every attempt.
        all_actions: rows carry the counterfactual ``full_loss`` / ``full_outcome``.
        package_version: ``biteband_sim.__version__`` of the collection that created it.
        crop_size_px: side of the square crops.
        code: ``CodeIdentity.to_json_dict()`` of the code that collected it (None: unknown, a
            data set from before code hashing, or a synthetic one).
        resumed_from_code: identities of other code whose rows it also holds (oldest first;
            ``source_sha256`` None where unknown), added by ``collect --resume-any-code``.
    """

    seed: int
    attempt_config: dict[str, Any]
    all_actions: bool
    package_version: str
    crop_size_px: int = CROP_SIZE_PX
    format: str = FORMAT_NAME
    version: int = FORMAT_VERSION
    code: dict[str, Any] | None = None
    resumed_from_code: tuple[dict[str, Any], ...] = ()

    @property
    def config_hash(self) -> str:
        return config_hash(self.attempt_config)

    def to_json_dict(self) -> dict[str, Any]:
        data = {
            "format": self.format,
            "version": self.version,
            "seed": self.seed,
            "all_actions": self.all_actions,
            "crop_size_px": self.crop_size_px,
            "config_hash": self.config_hash,
            "attempt_config": self.attempt_config,
            "package_version": self.package_version,
        }
        if self.code is not None:
            data["code"] = self.code
        if self.resumed_from_code:
            data["resumed_from_code"] = list(self.resumed_from_code)
        return data

    @classmethod
    def from_json_dict(cls, data: object, source: str) -> Manifest:
        """Parse a manifest.

        Raises:
            DatasetError: another format or version, missing or mistyped fields, or a
                ``config_hash`` that does not match ``attempt_config``.
        """
        if not isinstance(data, dict):
            raise DatasetError(f"{source}: not a JSON object")
        if data.get("format") != FORMAT_NAME:
            raise DatasetError(f"{source}: format {data.get('format')!r} is not {FORMAT_NAME!r}")
        if data.get("version") != FORMAT_VERSION:
            raise DatasetError(f"{source}: version {data.get('version')!r} unsupported; "
                               f"valid: {FORMAT_VERSION}")
        try:
            manifest = cls(
                seed=_typed(data, "seed", int), attempt_config=_typed(data, "attempt_config", dict),
                all_actions=_typed(data, "all_actions", bool),
                package_version=_typed(data, "package_version", str),
                crop_size_px=_typed(data, "crop_size_px", int),
                code=data["code"] if isinstance(data.get("code"), dict) else None,
                resumed_from_code=tuple(data["resumed_from_code"])
                if isinstance(data.get("resumed_from_code"), list) else ())
        except KeyError as exc:
            raise DatasetError(f"{source}: missing or mistyped field {exc.args[0]!r}") from None
        if data.get("config_hash") != manifest.config_hash:
            raise DatasetError(f"{source}: config_hash does not match attempt_config (edited?)")
        return manifest

    def check_same_collection(self, other: Manifest, root: Path) -> None:
        """Refuse to add ``other``'s rows to the data set described by ``self``.

        Raises:
            DatasetError: a different seed, AttemptConfig, ``--all-actions`` or crop size.
        """
        diffs = []
        if self.seed != other.seed:
            diffs.append(f"seed {self.seed} (asked {other.seed})")
        if self.config_hash != other.config_hash:
            diffs.append(f"attempt config {self.config_hash} (asked {other.config_hash})")
        if self.all_actions != other.all_actions:
            diffs.append(f"all_actions {self.all_actions} (asked {other.all_actions})")
        if self.crop_size_px != other.crop_size_px:
            diffs.append(f"crop size {self.crop_size_px} (asked {other.crop_size_px})")
        if diffs:
            raise DatasetError(f"{root} holds a different data set: {'; '.join(diffs)}; "
                               "use another --out or the same settings")


def _typed(data: dict[str, Any], key: str, kind: type) -> Any:
    value = data[key]
    # bool is an int subclass: an int field must not accept true/false and vice versa
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        raise KeyError(key)
    return value


def read_manifest(root: Path) -> Manifest:
    """The manifest of the data set at ``root``.

    Raises:
        DatasetError: no manifest, unreadable or invalid JSON, or any ``from_json_dict`` failure.
    """
    path = manifest_path(root)
    if not path.is_file():
        raise DatasetError(f"{root} is not a biteband data set (no {path.name})")
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise DatasetError(f"cannot read {path}: {exc}") from None
    return Manifest.from_json_dict(data, str(path))


def write_manifest(root: Path, manifest: Manifest) -> None:
    """Write ``manifest.json`` atomically."""
    with atomic_write(manifest_path(root), "w") as handle:
        json.dump(manifest.to_json_dict(), handle, indent=1, sort_keys=True)
        handle.write("\n")
