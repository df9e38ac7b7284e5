"""The Markdown files a user reads: a short README whose test command CI can find, and no
machine path or commit hash anywhere (they mean nothing on another machine or clone)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README_MAX_LINES = 250
MACHINE_PATH = re.compile(r"(/work/|/tmp/|/root/|/home/)")
# A hex word of 7-40 characters with a digit and a letter in it; a checksum labelled as one
# (a model card's "sha256 `...`", a run folder's "source ..." hash in an error message) is not
# a commit.
HEX_WORD = re.compile(r"(?<!sha256 `)(?<!source )"
                      r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}\b")


def _markdown_files() -> list[Path]:
    files = list(ROOT.glob("*.md"))
    for folder in ("docs", "models", "experiments", "assets", "biteband_sim"):
        files += (ROOT / folder).rglob("*.md")
    return sorted(files)


def test_the_readme_is_short_and_carries_ci_s_test_command():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= README_MAX_LINES
    block = text.split("<!-- test-command -->", 1)[1].split("<!-- /test-command -->", 1)[0]
    assert "python -m pytest" in block


def test_no_markdown_file_names_a_machine_path():
    hits = [f"{p.relative_to(ROOT)}:{i}: {line.strip()}" for p in _markdown_files()
            for i, line in enumerate(p.read_text().splitlines(), 1) if MACHINE_PATH.search(line)]
    assert hits == []


def test_no_markdown_file_names_a_commit():
    hits = [f"{p.relative_to(ROOT)}:{i}: {m.group(0)}" for p in _markdown_files()
            for i, line in enumerate(p.read_text().splitlines(), 1)
            for m in HEX_WORD.finditer(line)]
    assert hits == []
