"""The layout's promises: subpackages by layer (the layers themselves are import-linter's
contract in pyproject.toml, run by `make test`), docstring-only package files, the update
imports no simulator or plotting, no import cycle among mlddpg's modules (function-local
imports included), no module over 400 lines, no function over 60 lines."""

import ast
import subprocess
import sys
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "mlddpg"
HEAVY = ("mujoco", "gymnasium", "rerun", "matplotlib", "numba")


def _module(path: Path) -> str:
    parts = path.relative_to(PKG.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path, known: set[str]) -> set[str]:
    """The mlddpg modules ``path`` imports anywhere in it."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name in known}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for a in node.names:
                full = f"{node.module}.{a.name}"
                out.add(full if full in known else node.module)
    return {m for m in out if m in known}


def test_the_update_loads_no_simulator_and_no_plotting():
    code = ("import sys, mlddpg.learn.ddpg, mlddpg.learn.trainer, mlddpg.learn.engine; "
            f"print([m for m in {HEAVY!r} if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_no_import_cycle():
    files = {_module(p): p for p in PKG.rglob("*.py")}
    graph = {m: _imports(p, set(files)) - {m} for m, p in files.items()}
    state: dict[str, int] = {}

    def visit(m: str, path: list[str]) -> None:
        state[m] = 1
        for n in sorted(graph[m]):
            assert state.get(n) != 1, " -> ".join(path + [m, n])
            if n not in state:
                visit(n, path + [m])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [])


def test_no_function_over_60_lines():
    long = [f"{p.relative_to(PKG.parent)}:{n.lineno} {n.name} ({n.end_lineno - n.lineno + 1} lines)"
            for p in PKG.rglob("*.py") for n in ast.walk(ast.parse(p.read_text()))
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.end_lineno - n.lineno + 1 > 60]
    assert not long, long


def test_subpackages_only_and_docstring_only_package_files():
    top = sorted(p.name for p in PKG.iterdir() if p.suffix == ".py")
    assert top == ["__init__.py", "__main__.py"], top
    for init in PKG.glob("*/__init__.py"):
        body = ast.parse(init.read_text()).body
        if init.parent.name == "cli":  # the console entry point mlddpg.cli:app
            continue
        if init.parent.name == "envs":  # registers the plants' Gymnasium ids, and nothing else
            assert [ast.unparse(n) for n in body[1:]] == [
                "from mlddpg.envs.registration import register_plants", "register_plants()"], init
            continue
        assert len(body) == 1 and isinstance(body[0], ast.Expr), f"{init}: docstring only"


def test_no_module_over_400_lines():
    long = [f"{p.relative_to(PKG.parent)} ({n} lines)" for p in PKG.rglob("*.py")
            if (n := len(p.read_text().splitlines())) > 400]
    assert not long, long


def test_make_repro_installs_the_pipeline_and_make_test_the_dev_tools(tmp_path):
    """`make repro` on a fresh clone installs [pipeline] only (DVC, not Ray and pytest); `make
    test` installs [dev] even after `make repro` (its own stamp)."""
    import shutil
    import subprocess

    root = Path(__file__).resolve().parents[1]
    for name in ("Makefile", "pyproject.toml"):
        shutil.copy(root / name, tmp_path / name)
    dry = lambda target: subprocess.run(["make", "-n", target], cwd=tmp_path, capture_output=True,  # noqa: E731
                                        text=True, check=True).stdout
    repro, test = dry("repro"), dry("test")
    assert '-e ".[pipeline]"' in repro and ".[dev]" not in repro
    assert '-e ".[dev]"' in test
    (tmp_path / ".venv").mkdir()
    stamp = next(line for line in repro.splitlines() if "touch" in line).split()[-1]
    (tmp_path / stamp).touch()           # as after a `make repro`
    assert '-e ".[dev]"' in dry("test") and "pip install" not in dry("repro")


PARAMS_NAMES = {"p", "params", "d", "c", "cfg"}  # what the command modules call params and its sections


def _rooted_attribute(node: ast.AST) -> bool:
    """``p.section.field`` / ``d.field``: a value read off the params or a section of them."""
    while isinstance(node, ast.Attribute):
        node = node.value
    return isinstance(node, ast.Name) and node.id in PARAMS_NAMES


def test_the_cli_resolves_no_default():
    """cli/ parses; build/ decides: no `x or p.section.field` fallback, no path template filled,
    no ConfigError-style range check of an option in the command modules (help texts, which
    only show a default, are cli/help.py's)."""
    found = []
    for path in sorted((PKG / "cli").glob("*.py")):
        if path.name in ("help.py", "reference.py"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.BoolOp) and isinstance(node.op, ast.Or) and any(
                    isinstance(v, ast.Attribute) and _rooted_attribute(v) for v in node.values[1:]):
                found.append(f"{path.name}:{node.lineno}: {ast.unparse(node)}")
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                    and node.func.attr == "format" and _rooted_attribute(node.func.value) \
                    and isinstance(node.func.value, ast.Attribute):
                found.append(f"{path.name}:{node.lineno}: {ast.unparse(node)}")
    assert not found, "defaults resolved in cli/ (move them to build/):\n" + "\n".join(found)
