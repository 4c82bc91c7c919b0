"""docs/architecture.md names every module of mlddpg/: a module added without its line there
fails here, named. Modules are named in backticks by their path under mlddpg/
(`learn/engine.py`; the two top-level files as `mlddpg/__init__.py` and `mlddpg/__main__.py`);
a subpackage's docstring-only `__init__.py` owns nothing and needs no line
(tests/test_structure.py keeps them so)."""

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "mlddpg"
PAGE = ROOT / "docs" / "architecture.md"


def _docstring_only(path: Path) -> bool:
    body = ast.parse(path.read_text()).body
    return len(body) == 1 and isinstance(body[0], ast.Expr)


def modules() -> list[str]:
    """Every module under mlddpg/ that owns something, as the page names it."""
    out = []
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG).as_posix()
        if path.parent == PKG:
            out.append(f"mlddpg/{rel}")
        elif not (path.name == "__init__.py" and _docstring_only(path)):
            out.append(rel)
    return out


def test_architecture_md_names_every_module():
    named = set(re.findall(r"`([\w./-]+)`", PAGE.read_text()))
    found = modules()
    assert "learn/engine.py" in found and "mlddpg/__main__.py" in found
    missing = [m for m in found if m not in named and f"mlddpg/{m}" not in named]
    assert not missing, f"docs/architecture.md does not name {missing}: add a line for each"
