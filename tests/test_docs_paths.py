"""Every repository path README.md and the user docs (docs/*.md; docs/results/ is a dated
archive, left out) quote exists: a markdown link's target (relative to the doc's folder), a
path in backticks (inline or fenced, every word of a command) that starts with one of the
repository's top-level folders or files (relative to the root), a backticked .py, .md,
.yaml or .sh file alone (found from the root, the doc's folder or the package:
`learn/engine.py`), and a module of the repository a command runs with `python -m` (a
package: its __main__.py). `#anchors`, `:line` suffixes and trailing punctuation are stripped;
outputs under data/, placeholders and globs (`<name>`, `{env}`, `*`, `...`) and Gymnasium ids
(`mlddpg/TwoLinkArm-v0`) do not count."""

import re
from pathlib import Path

ROOT = Path(__file__).parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
# where a root-relative path starts: the top-level folders (data/ is generated: not checked;
# params/ is gone, so a quote of it fails) and files
FOLDERS = ("mlddpg/", "benchmarks/", "studies/", "tools/", "tests/", "docs/", ".ci/", "params/")
FILES = ("Makefile", "README.md", "CITATION.cff", "dvc.yaml", "dvc.lock", "params.yaml",
         "pyproject.toml", "mkdocs.yml")
PACKAGES = "mlddpg|benchmarks|studies|tools|tests"  # what a doc's `python -m` may name of the repository
MADE = {".venv-sb3", ".venv-d3rlpy"}  # made by a Makefile target the doc names beside it
PLACEHOLDER = re.compile(r"[<>{}*?\[\]$]|\.\.\.|…|-v\d+$")
FENCE = re.compile(r"^(```|~~~)[^\n]*\n(.*?)^\1\s*$", re.S | re.M)


def _clean(token: str) -> str:
    """A quoted path without quotes, brackets, trailing punctuation, #anchor or :line."""
    token = token.strip("\"'()[],;").rstrip(".:!?")
    token = token.split("#", 1)[0]
    return re.sub(r":[^/]*$", "", token)  # engine.py:64, engine.py:64-70, cli/__init__.py:app


def _links(text: str) -> set[str]:
    """Markdown link targets (inline and reference-style) that are not URLs or anchors."""
    found = re.findall(r"\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)", text)
    found += re.findall(r"^\s*\[[^\]]+\]:\s*(\S+)", text, re.M)
    return {_clean(t) for t in found if not re.match(r"[a-z][\w+.-]*:|#", t)} - {""}


def _code(text: str) -> tuple[list[str], list[str]]:
    """(the fenced blocks, the inline code spans)."""
    return [m.group(2) for m in FENCE.finditer(text)], re.findall(r"``?([^`]+?)``?", FENCE.sub("", text))


def _quoted(text: str) -> tuple[set[str], set[str]]:
    """(every word of the backticked text, the inline code spans that are one word)."""
    blocks, spans = _code(text)
    words = {w for chunk in blocks + spans for w in re.split(r"[\s=]+", chunk) if w}
    return {_clean(w) for w in words} - {""}, {_clean(s) for s in spans if not re.search(r"\s", s)}


def _skipped(path: str) -> bool:
    return path.startswith("data/") or path in MADE or bool(PLACEHOLDER.search(path))


def _module_missing(name: str) -> bool:
    """Whether ``python -m name`` finds no module or runnable package of the repository."""
    path = ROOT.joinpath(*name.split("."))
    return not (path.with_suffix(".py").is_file() or (path / "__main__.py").is_file())


def _file_missing(path: str, here: Path) -> bool:
    """Whether a backticked file name alone is in none of the root, ``here`` and the package."""
    return not any((base / path).exists() for base in (ROOT, here, ROOT / "mlddpg"))


def missing_paths(doc: Path) -> list[str]:
    """The paths ``doc`` quotes that the repository does not have."""
    text, here = doc.read_text(), doc.parent
    words, alone = _quoted(text)
    missing = {link for link in _links(text) if not _skipped(link) and not (here / link).exists()}
    missing |= {path for path in words if (path.startswith(FOLDERS) or path in FILES)
                and not _skipped(path) and not (ROOT / path).exists()}
    missing |= {path for path in alone if re.search(r"\.(py|md|yaml|sh)$", path)
                and not path.startswith(FOLDERS) and not _skipped(path) and _file_missing(path, here)}
    run = rf"-m\s+((?:{PACKAGES})(?:\.\w+)*)"
    modules = {m for chunk in sum(_code(text), []) for m in re.findall(run, chunk)}
    missing |= {f"-m {m}" for m in modules if _module_missing(m)}
    return sorted(missing)


def test_every_repository_path_the_docs_quote_exists():
    missing = [f"{doc.relative_to(ROOT)}: {path}" for doc in DOCS for path in missing_paths(doc)]
    assert not missing, "paths the docs quote that do not exist:\n" + "\n".join(missing)


def test_the_path_rules(tmp_path):
    """What counts, what is stripped and what is skipped, on a made-up doc in docs/."""
    doc = tmp_path / "docs" / "x.md"
    doc.parent.mkdir()
    (doc.parent / "there.md").write_text("")
    doc.write_text(
        "See [a](there.md#part), [b](https://example.org/x), [c](#top), [d](gone.md) and\n"
        "`mlddpg/learn/engine.py:64`, `tests/test_docs_paths.py`. `Makefile`, (`docs/speed.md#x`),\n"
        "`python -m benchmarks.speed learn` and `python benchmarks/bench.py learn`; `mlddpg/nope/`.\n"
        "`python -m mlddpg train`, `python -m pytest`, `python -m benchmarks.bench fqe`.\n"
        "Skipped: `data/erd/x.npz`, `studies/<name>/`, `docs/{page}.md`, `tools/*.sh`, `mlddpg/...`,\n"
        "`mlddpg/TwoLinkArm-v0`, `.venv-sb3`.\n"
        "```bash\npython studies/none/run.py --out=tools/missing.sh\n```\n")
    assert missing_paths(doc) == ["-m benchmarks.bench", "benchmarks/bench.py", "gone.md", "mlddpg/nope/",
                                  "studies/none/run.py", "tools/missing.sh"]
