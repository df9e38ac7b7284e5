"""No function in biteband_sim is longer than a screen (60 lines) unless its docstring says why."""

from __future__ import annotations

import ast
from pathlib import Path

import biteband_sim

PACKAGE_DIR = Path(biteband_sim.__file__).parent
MAX_LINES = 60
# A longer function's docstring holds this phrase and the reason after it.
REASON_MARK = "longer than 60 lines:"


def long_functions(root: Path = PACKAGE_DIR) -> list[str]:
    """``path:line name (N lines)`` of every function over MAX_LINES lines (def to last line)
    whose docstring does not give the reason."""
    found = []
    for path in sorted(root.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            n_lines = node.end_lineno - node.lineno + 1
            if n_lines > MAX_LINES and REASON_MARK not in (ast.get_docstring(node) or ""):
                found.append(f"{path.relative_to(root.parent)}:{node.lineno} {node.name} ({n_lines} lines)")
    return found


def test_no_function_is_longer_than_a_screen_without_a_reason():
    assert not long_functions(), "split these, or say why in the docstring:\n" + "\n".join(long_functions())


def test_a_long_function_is_found_unless_its_docstring_gives_the_reason(tmp_path):
    body = "".join(f"    x{i} = {i}\n" for i in range(MAX_LINES))
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "m.py").write_text(f"def long():\n{body}\n\ndef short():\n    return 1\n")
    assert long_functions(tmp_path / "pkg") == [f"pkg/m.py:1 long ({MAX_LINES + 1} lines)"]
    (tmp_path / "pkg" / "m.py").write_text(
        f'def long():\n    """Does it all. {REASON_MARK} one numba kernel."""\n{body}')
    assert long_functions(tmp_path / "pkg") == []
