"""Each DVC stage's code dependencies, derived from the package's import graph.

A stage's command is one or more `mlddpg COMMAND ...` calls (``&&``-chained, as the sweep reads
them: ``pipeline.sweep.calls_of``); the code a call can run is ``import_graph.closure`` of the
module of ``mlddpg.cli`` that registers COMMAND. The other command modules are imported by
``mlddpg/cli/__init__.py`` only to register their commands; none of their functions runs, so
they are no dependency. That keeps the caching fine-grained: `mlddpg train` imports nothing of
``mlddpg.report``, so editing the report reruns no training. A subpackage whose every module a
stage needs is listed as its folder (``mlddpg/envs`` always whole: ``import_graph.WHOLE``).

The stages are read through DVC's own API (as ``mlddpg sweep`` does), so templating, matrices
and ``foreach`` are DVC's. Nothing is exempt: every module a stage runs is a dependency.

    python -m mlddpg.pipeline.deps --check      # every stage missing a dependency; exit 1
    python -m mlddpg.pipeline.deps --write      # set every stage's code deps in dvc.yaml
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from mlddpg.pipeline.import_graph import PACKAGE, WHOLE, _graph, closure, command_modules, module_file

STAGE = re.compile(r"^  ([\w-]+):\s*$")
DEPS = re.compile(r"^(\s+)deps:\s*$")


def required(cmd: str | list[str]) -> set[str]:
    """The files of every module a stage command can run (``mlddpg.envs`` with its assets)."""
    from mlddpg.pipeline.sweep import calls_of

    commands, mods = command_modules(), set()
    for call in calls_of(cmd):
        name = call[1] if len(call) > 1 else None   # `mlddpg COMMAND ...`, as the sweep reads it
        if name not in commands:
            raise SystemExit(f"stage command {cmd!r}: no `mlddpg {name}` command")
        mods |= closure(commands[name])
    return {module_file(m) for m in mods}


def _packages() -> dict[str, set[str]]:
    """Each subpackage's folder -> the files of all its modules (sub-subpackages included)."""
    files = {module_file(m) for m in _graph().modules}
    return {str(Path(f).parent): {g for g in files if g.startswith(str(Path(f).parent) + "/")}
            for f in files if f.endswith("__init__.py") and f != f"{PACKAGE}/__init__.py"}


def listing(files: set[str]) -> list[str]:
    """``files`` as dvc.yaml entries: a subpackage as its folder where all of it is needed
    (always for ``WHOLE``), the other files one by one; sorted."""
    out, covered = [], set()
    whole = {module_file(w).rpartition("/")[0] for w in WHOLE}
    for folder, members in sorted(_packages().items(), key=lambda kv: kv[0].count("/")):
        if any(folder.startswith(c + "/") for c in covered):
            continue
        if members <= files or (folder in whole and members & files):
            out.append(folder)
            covered.add(folder)
    out += [f for f in files if not any(f.startswith(c + "/") for c in covered)]
    return sorted(out)


def _covers(entry: str, file: str) -> bool:
    return file == entry or file.startswith(entry.rstrip("/") + "/")


def stages(root: Path) -> dict[str, tuple[list[str], set[str]]]:
    """Every stage variant of ``root``'s dvc.yaml -> (its code deps, the files it needs)."""
    from mlddpg.pipeline.sweep import open_repo

    with open_repo(root) as repo:
        found = [(st.name, st.cmd, [d.def_path for d in st.deps]) for st in repo.index.stages
                 if st.cmd]
    return {name: ([d for d in deps if _covers(PACKAGE, d)], required(cmd))
            for name, cmd, deps in found}


def missing(root: Path) -> list[tuple[str, list[str]]]:
    """(stage variant, files it needs that no code dependency covers), for each stale one."""
    out = []
    for name, (deps, need) in stages(root).items():
        miss = sorted(f for f in need if not any(_covers(d, f) for d in deps))
        if miss:
            out.append((name, miss))
    return out


def write(root: Path) -> None:
    """Set each stage's code deps in dvc.yaml to what its variants need; data deps, comments
    and everything else stay as they are."""
    need: dict[str, set[str]] = {}
    for name, (_, files) in stages(root).items():
        need.setdefault(name.split("@")[0], set()).update(files)
    path, out, stage, indent = root / "dvc.yaml", [], None, None
    for line in path.read_text().splitlines() + [""]:
        if indent is not None and not line.startswith(indent + "- "):
            out += [f"{indent}- {e}" for e in listing(need.get(stage, set()))]
            indent = None
        if m := STAGE.match(line):
            stage = m.group(1)
        elif m := DEPS.match(line):
            indent = m.group(1) + "  "
        elif indent is not None and _covers(PACKAGE, line.strip()[2:].split("#")[0].strip()):
            continue
        out.append(line)
    text = "\n".join(out[:-1]) + "\n"
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    tmp.replace(path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mlddpg.pipeline.deps", description=__doc__.split("\n")[0])
    ap.add_argument("--root", type=Path, default=Path("."), help="the project root (holds dvc.yaml)")
    what = ap.add_mutually_exclusive_group(required=True)
    what.add_argument("--check", action="store_true", help="list stages missing a dependency")
    what.add_argument("--write", action="store_true", help="set every stage's code deps")
    args = ap.parse_args(argv)
    if args.write:
        write(args.root)
        return 0
    stale = missing(args.root)
    for name, files in stale:
        print(f"{name}: missing {' '.join(files)}")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
