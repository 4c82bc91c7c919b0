"""Each DVC stage's code dependencies and params, derived: the code from the package's import
graph, the params from what each `mlddpg` call reads (``build.command_params``).

A stage's command is one or more `mlddpg COMMAND ...` calls (``&&``-chained, as the sweep reads
them: ``pipeline.sweep.calls_of``); the code a call can run is ``import_graph.closure`` of the
module of ``mlddpg.cli`` that registers COMMAND. The other command modules are imported by
``mlddpg/cli/__init__.py`` only to register their commands; none of their functions runs, so
they are no dependency. That keeps the caching fine-grained: `mlddpg train` imports nothing of
``mlddpg.report``, so editing the report reruns no training. A subpackage whose every module a
stage needs is listed as its folder (``mlddpg/envs`` always whole: ``import_graph.WHOLE``).

The stages are read through DVC's own API (as ``mlddpg sweep`` does), so templating, matrices
and ``foreach`` are DVC's. Nothing is exempt: every module a stage runs is a dependency.

Params the same way: a stage lists every params.yaml key its calls read and their command
lines do not set (``build.command_params.reads``; a section read whole as its name). The
entries of other sections (the plant's ``${item.env}``, the grids' values its command is
templated with, the studies' sections) are the stage's own and stay as written.

    python -m mlddpg.pipeline.deps --check      # every stage missing a dependency; exit 1
    python -m mlddpg.pipeline.deps --write      # set every stage's code deps and params in dvc.yaml
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from mlddpg.build.command_params import SECTIONS, reads, section_keys
from mlddpg.pipeline.import_graph import PACKAGE, WHOLE, _graph, closure, command_modules, module_file

STAGE = re.compile(r"^  ([\w-]+):\s*$")
DEPS = re.compile(r"^(\s+)deps:\s*$")
PARAMS = re.compile(r"^(\s+)params:\s*(?:([&*])([\w-]+))?\s*$")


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


def _with_protocol(root: Path, into: Path) -> Path:
    """A copy of ``root``'s dvc.yaml under params.yaml with the paper's protocol set
    (``config.protocol.PAPER``): the stages whose matrix is empty at the quick default (the
    controls, ...) get variants there, so their deps are derived too."""
    import yaml

    from mlddpg.config.protocol import PAPER

    raw = yaml.safe_load((root / "params.yaml").read_text()) or {}
    for key, value in PAPER.items():
        section, _, name = key.partition(".")
        raw.setdefault(section, {})[name] = value
    into.mkdir(parents=True, exist_ok=True)
    (into / "dvc.yaml").write_text((root / "dvc.yaml").read_text())
    (into / "params.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    (into / ".dvc").mkdir(exist_ok=True)
    (into / ".dvc" / "config").write_text("[core]\n    no_scm = true\n")
    return into


def _variants(root: Path) -> dict[str, tuple[str, list[str], set[str]]]:
    """Every stage variant of ``root``'s dvc.yaml, under its params.yaml and under the paper's
    protocol -> (its command, its code deps, the params it lists)."""
    import tempfile

    from mlddpg.pipeline.sweep import open_repo

    found = {}
    with tempfile.TemporaryDirectory() as tmp:
        for where in (root, _with_protocol(root, Path(tmp))):
            with open_repo(where) as repo:
                for st in repo.index.stages:
                    if st.cmd and st.name not in found:
                        code = [d.def_path for d in st.deps if _covers(PACKAGE, d.def_path)]
                        found[st.name] = (st.cmd, code, _listed_params(st))
    return found


def stages(root: Path, variants: dict | None = None) -> dict[str, tuple[list[str], set[str]]]:
    """Every stage variant (``_variants``) -> (its code deps, the files it needs)."""
    variants = _variants(root) if variants is None else variants
    return {name: (deps, required(cmd)) for name, (cmd, deps, _) in variants.items()}


def _stale(rows: dict[str, tuple], covers) -> list[tuple[str, list[str]]]:
    """(stage variant, what it needs that ``covers(listed, item)`` finds unlisted), stale ones."""
    out = []
    for name, (listed, need) in rows.items():
        miss = sorted(x for x in need if not covers(listed, x))
        if miss:
            out.append((name, miss))
    return out


def missing(root: Path, variants: dict | None = None) -> list[tuple[str, list[str]]]:
    """(stage variant, files it needs that no code dependency covers), for each stale one."""
    return _stale(stages(root, variants), lambda deps, f: any(_covers(d, f) for d in deps))


def needed_params(cmd: str | list[str]) -> set[str]:
    """The params.yaml keys a stage command's calls read and do not set."""
    from mlddpg.pipeline.sweep import calls_of

    return set().union(*(reads(call) for call in calls_of(cmd)))


def _listed_params(stage) -> set[str]:
    """The params.yaml keys a DVC stage lists."""
    from dvc.dependency.param import ParamsDependency

    keys: set[str] = set()
    for d in stage.deps:
        if isinstance(d, ParamsDependency) and Path(d.def_path).name == "params.yaml":
            keys |= set(d.params or [])
    return keys


def _lists(listed: set[str], key: str) -> bool:
    return any(key == e or key.startswith(e + ".") for e in listed)


def param_stages(root: Path, variants: dict | None = None) -> dict[str, tuple[set[str], set[str]]]:
    """Every stage variant (``_variants``) -> (the params it lists, the params it reads)."""
    variants = _variants(root) if variants is None else variants
    return {name: (listed, needed_params(cmd)) for name, (cmd, _, listed) in variants.items()}


def missing_params(root: Path, variants: dict | None = None) -> list[tuple[str, list[str]]]:
    """(stage variant, params it reads that it does not list), for each stale one."""
    return _stale(param_stages(root, variants), _lists)


def param_listing(keys: set[str]) -> list[str]:
    """``keys`` as dvc.yaml entries: a section read whole as its name, the rest key by key."""
    whole = sorted(s for s in SECTIONS if section_keys(s) <= keys)
    return whole + sorted(k for k in keys if k.split(".")[0] not in whole)


def _own(entry: str) -> bool:
    """Whether a params entry is derived (a key of a config section) rather than the stage's own."""
    return "${" not in entry and entry.split(".")[0] in SECTIONS


def _with_params(lines: list[str], need: dict[str, set[str]]) -> list[str]:
    """dvc.yaml's lines with each stage's derived params entries set to ``need[stage]``; its own
    entries kept, in their order; YAML anchors and aliases of params lists written out."""
    out, stage, indent, kept, anchor, anchored = [], None, None, [], None, {}
    for line in lines + [""]:
        if indent is not None and line.startswith(indent + "- "):
            entry = line.strip()[2:].split("#")[0].strip()
            if not _own(entry):
                kept.append(entry)
            continue
        if indent is not None:
            anchored[anchor] = kept
            out += [f"{indent}- {e}" for e in kept + param_listing(need.get(stage, set()))]
            indent = None
        if m := STAGE.match(line):
            stage = m.group(1)
        elif m := PARAMS.match(line):
            indent, anchor = m.group(1) + "  ", m.group(3)
            kept = list(anchored[anchor]) if m.group(2) == "*" else []
            line = f"{m.group(1)}params:"
        out.append(line)
    return out[:-1]


def write(root: Path) -> None:
    """Set each stage's code deps in dvc.yaml to what its variants need; data deps, comments
    and everything else stay as they are."""
    variants = _variants(root)   # read once: DVC's index under both params files
    need: dict[str, set[str]] = {}
    for name, (_, files) in stages(root, variants).items():
        need.setdefault(name.split("@")[0], set()).update(files)
    need_params: dict[str, set[str]] = {}
    for name, (_, keys) in param_stages(root, variants).items():
        need_params.setdefault(name.split("@")[0], set()).update(keys)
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
    text = "\n".join(_with_params(out[:-1], need_params)) + "\n"
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    tmp.replace(path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m mlddpg.pipeline.deps", description=__doc__.split("\n")[0])
    ap.add_argument("--root", type=Path, default=Path("."), help="the project root (holds dvc.yaml)")
    what = ap.add_mutually_exclusive_group(required=True)
    what.add_argument("--check", action="store_true", help="list stages missing a dependency or a param")
    what.add_argument("--write", action="store_true", help="set every stage's code deps and params")
    args = ap.parse_args(argv)
    if args.write:
        write(args.root)
        return 0
    variants = _variants(args.root)
    stale = missing(args.root, variants)
    for name, files in stale:
        print(f"{name}: missing {' '.join(files)}")
    unlisted = missing_params(args.root, variants)
    for name, keys in unlisted:
        print(f"{name}: missing params {' '.join(keys)}")
    return 1 if stale or unlisted else 0


if __name__ == "__main__":
    sys.exit(main())
