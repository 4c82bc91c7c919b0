"""``python -m mlddpg``: the ``mlddpg`` command line."""

from mlddpg.cli import app

app()
