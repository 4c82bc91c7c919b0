"""The ``mlddpg`` command line (typer, rich): one module per command group, each parsing its
options, looking up the registries and calling one library function.

``app`` (``cli/app.py``) is the console entry point ``mlddpg.cli:app``; importing the command
modules below registers their commands with it, in the pipeline's order (``--help`` lists
them so). The commands keep their library imports inside the command function, so
``mlddpg --help`` loads no simulator.
"""
# isort: skip_file

from mlddpg.cli.app import app
from mlddpg.cli import collect, pretrain, train, tune, evaluate, report, sweep  # noqa: F401 (registers)

__all__ = ["app"]
