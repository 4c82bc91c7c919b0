"""The package's import graph (grimp): which modules an `mlddpg` command can run.

An `mlddpg COMMAND` call runs the module of ``mlddpg.cli`` that registers COMMAND and every
module it imports, directly or indirectly, at module level or inside a function (grimp sees
both), with the ``__init__.py`` of every package on the way. ``mlddpg.envs`` counts whole
(``WHOLE``): plant modules are imported by name and the MJCF assets read at run time. The
pipeline's stage dependencies (``pipeline.deps``) and the code hash a checkpoint records
(``code_identity``) both come from here. Nothing here imports DVC or the CLI.
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

PACKAGE = "mlddpg"
WHOLE = ("mlddpg.envs",)  # reached by name at run time (plant modules, entry points, assets)


@cache
def _graph():
    import grimp

    return grimp.build_graph(PACKAGE, cache_dir=None)


def _root() -> Path:
    return Path(__import__(PACKAGE).__file__).resolve().parent.parent


def command_modules() -> dict[str, str]:
    """Each `mlddpg` command's name -> the module of ``mlddpg.cli`` that registers it (read off
    the ``@app.command(...)`` decorators; the pipeline layer imports no CLI)."""
    out = {}
    for path in sorted((_root() / PACKAGE / "cli").glob("*.py")):
        for fn in ast.parse(path.read_text()).body:
            for dec in getattr(fn, "decorator_list", []):
                if isinstance(dec, ast.Call) and ast.unparse(dec.func) == "app.command":
                    name = dec.args[0].value if dec.args else fn.name.replace("_", "-")
                    out[name] = f"{PACKAGE}.cli.{path.stem}"
    return out


def module_file(module: str) -> str:
    """The path of a module's source, relative to the project root."""
    path = Path(*module.split("."))
    package = _root() / path / "__init__.py"
    return str(path / "__init__.py") if package.is_file() else str(path) + ".py"


def closure(module: str) -> set[str]:
    """The modules that running ``module``'s functions can import, with their packages."""
    mods = {module} | _graph().find_upstream_modules(module)
    mods = {m for m in mods if m == PACKAGE or m.startswith(PACKAGE + ".")}
    for m in list(mods):
        parts = m.split(".")
        mods |= {".".join(parts[:i]) for i in range(1, len(parts))}
    for whole in WHOLE:
        if any(m == whole or m.startswith(whole + ".") for m in mods):
            mods |= {m for m in _graph().modules if m.startswith(whole + ".")} | {whole}
    return mods


def code_identity(command: str) -> dict:
    """What a checkpoint records of the code that wrote it: the package version and a SHA-256
    of every file `mlddpg COMMAND` can run (``closure``, the assets of ``WHOLE`` included),
    the command line's own modules aside (help texts and progress bars compute nothing)."""
    import hashlib

    root, h = _root(), hashlib.sha256()
    files = {module_file(m) for m in closure(command_modules()[command])
             if m != f"{PACKAGE}.cli" and not m.startswith(f"{PACKAGE}.cli.")}
    for whole in WHOLE:
        if module_file(whole) in files:
            folder = root / module_file(whole).rpartition("/")[0]
            files |= {str(f.relative_to(root)) for f in folder.rglob("*") if f.is_file()
                      and "__pycache__" not in f.parts and f.suffix not in (".pyc", ".nbc", ".nbi")}
    for f in sorted(files):
        h.update(f.encode() + b"\0" + (root / f).read_bytes() + b"\0")
    return {"mlddpg_version": __import__(PACKAGE).__version__, "code_sha256": h.hexdigest()}
