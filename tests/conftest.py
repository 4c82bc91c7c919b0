import dataclasses
import os
from pathlib import Path

# rich draws boxes at 80 columns, which breaks substring asserts on error messages.
os.environ.setdefault("TERMINAL_WIDTH", "200")
os.environ.setdefault("_TYPER_FORCE_DISABLE_TERMINAL", "1")
os.environ.setdefault("DVC_NO_ANALYTICS", "1")

import pytest

from mlddpg.config.params import Params
from mlddpg.data import collect, erd


@pytest.fixture(scope="session")
def arm_erd():
    """3 episodes (3,000 transitions) of the arm, seed 0."""
    return collect.collect(Params(), "arm2", 3000, seed=0)


@pytest.fixture(scope="session")
def terminal_tr(arm_erd):
    """The arm's o_unrelated transitions with every 7th one marked terminal (the learning
    steps' reference tests then see the bootstrap cut)."""
    import torch

    from mlddpg.data.replay import Transitions

    t = Transitions.from_erd(arm_erd, "unrelated")
    terminal = torch.zeros(len(t))
    terminal[::7] = 1.0
    return dataclasses.replace(t, terminal=terminal)


@pytest.fixture(scope="session")
def arm_erd_file(arm_erd, tmp_path_factory):
    path = tmp_path_factory.mktemp("erd") / "arm2-s0.npz"
    erd.save(arm_erd, path)
    return path


@pytest.fixture(scope="session")
def params_file(tmp_path_factory):
    """An explicit params file holding the built-in defaults (an empty mapping), for every CLI
    call: without ``--params`` the CLI reads ./params.yaml, which `make paper` rewrites."""
    path = tmp_path_factory.mktemp("params") / "defaults.yaml"
    path.write_text("# empty: mlddpg.config.params.Params() defaults\n")
    return path


@dataclasses.dataclass
class TinyRepro:
    path: Path
    ran: set


@pytest.fixture(scope="session")
def tiny_repro(tmp_path_factory):
    """The tiny pipeline (tests/tinyrepo.py) after one `dvc repro`: read it, copy it to change
    it (tests/test_pipeline.py) or compare with it (tests/test_sweep.py)."""
    from tinyrepo import repro, tiny_repo

    repo = tiny_repo(tmp_path_factory.mktemp("tiny") / "repo")
    ran, _ = repro(repo)
    return TinyRepro(repo, ran)
