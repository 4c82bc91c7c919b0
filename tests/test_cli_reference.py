"""docs/cli.md is the command line reference the typer app generates now
(mlddpg/cli/reference.py): a changed command, option, help text or default fails here until
`python -m mlddpg.cli.reference --write docs/cli.md` (or `make docs`) writes the page again."""

import os
import subprocess
import sys
from pathlib import Path

import typer

from mlddpg.cli import reference

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "cli.md"


def test_docs_cli_md_is_what_the_generator_writes():
    assert PAGE.read_text(encoding="utf-8") == reference.generated(), (
        "docs/cli.md is out of date: run python -m mlddpg.cli.reference --write docs/cli.md")


def test_the_page_does_not_depend_on_the_params_file_around(tmp_path):
    """--check from a folder whose params.yaml changes every default: the page still matches
    (the defaults shown are the built-in ones), and a changed page is caught (exit 1)."""
    (tmp_path / "params.yaml").write_text("train: {steps: 7}\ncollect: {size: 11}\n")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    check = [sys.executable, "-m", "mlddpg.cli.reference", "--check"]
    ok = subprocess.run([*check, str(PAGE)], cwd=tmp_path, capture_output=True, text=True,
                        env=env, timeout=120)
    assert ok.returncode == 0, ok.stderr
    stale = tmp_path / "cli.md"
    stale.write_text(PAGE.read_text(encoding="utf-8").replace("`--steps`", "`--step`"))
    bad = subprocess.run([*check, str(stale)], cwd=tmp_path, capture_output=True, text=True,
                         env=env, timeout=120)
    assert bad.returncode == 1 and "--write" in bad.stderr


def test_render_reads_each_option_off_the_typer_app():
    toy = typer.Typer(add_completion=False, help="A toy.")

    @toy.command()
    def go(where: Path = typer.Argument(..., help="a folder"),
           count: int = typer.Option(3, help="how many <n> | all"),
           fast: bool = typer.Option(False, help="hurry")) -> None:
        """Go somewhere.

        Second paragraph."""

    @toy.command()
    def stay() -> None:
        """Stay."""

    page = reference.render(toy, prog="toy")
    assert "| [`toy go`](#toy-go) | Go somewhere. |" in page
    assert "```\ntoy go [OPTIONS] WHERE\n```" in page and "Second paragraph." in page
    assert "| `WHERE` | path | required | a folder |" in page
    assert r"| `--count` | int | `3` | how many &lt;n&gt; \| all |" in page
    assert "| `--fast` / `--no-fast` | flag | `--no-fast` | hurry |" in page
    assert "## toy stay" in page and "--help" not in page
