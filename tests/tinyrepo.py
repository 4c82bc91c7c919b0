"""A tiny copy of the project for pipeline tests: dvc.yaml, the package and params.yaml at
the built-in defaults with tiny sizes (minutes on 2 cores), in a fresh git repository."""

import dataclasses
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

from mlddpg.config.params import Params

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent

def _cell(name: str, algo: str = "mlddpg", objective: str = "predictive", mode: str = "frozen",
          model: str = "") -> dict:
    return {"name": name, "algo": algo, "objective": objective, "mode": mode, "model": model}


TINY = {
    "grid": {"obs": ["unrelated"], "size": [1000], "seeds": "0-1"},
    "octopus_grid": {"obs": ["redundant"], "size": [200], "seeds": "0", "steps": 200, "collect_size": 200},
    "collect": {"size": 1500},
    "pretrain": {"steps": 40},
    "train": {"steps": 200, "eval_interval": 20, "checkpoint_interval": 40},
    "report": {"final_steps": 100, "bootstrap_samples": 500, "probe_samples": 400},
    "gym": {"eval_episodes": 2},
    "representation": {"objectives": ["reward"], "obs": ["unrelated"], "size": 1000,
                       "auxiliary": ["predictive"]},
    "tasks": [{"name": "pendulum", "env": "Pendulum-v1", "size": 600, "seeds": "0", "steps": 100}],
    "study": {"learners": ["td3bc"], "obs": ["unrelated"], "size": 1000,
              # every key spelled: dvc.yaml interpolates each one
              "cells": [_cell("end-to-end", "ddpg"), _cell("reward", objective="reward", model="-reward")],
              "bench_cells": [_cell("predictive-aux", "ddpg", mode="auxiliary")]},
    "online": {"warmup": 200},
    "fqe": {"steps": 40, "target_update": 20, "truth_episodes": 1, "bootstrap_samples": 200},
    "fqe_study": {"obs": ["unrelated"], "size": 1000, "steps": 100, "snapshot_interval": 50},
    "online_grid": {"obs": ["unrelated"], "runs": [{"name": "arm2", "env": "arm2", "seeds": "0-1",
                                                    "steps": 200}]},
}


def _plain(obj):
    """The built-in defaults (a dataclass tree) as params.yaml spells them."""
    if dataclasses.is_dataclass(obj):
        return {f.name: _plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (tuple, list)):
        return [_plain(v) for v in obj]
    return obj


def _defaults() -> dict:
    """Params() as params.yaml spells it: a stage's selections (``*_defaults``) sit in its section."""
    out = _plain(Params())
    for name in [k for k in out if k.endswith("_defaults")]:
        out[name[: -len("_defaults")]].update(out.pop(name))
    return out


def _merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(base.get(k, {}), v) if isinstance(v, dict) else v
    return out


def env_of(repo: Path) -> dict:
    return os.environ | {"PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}",
                         "DVC_NO_ANALYTICS": "1", "DVC_SITE_CACHE_DIR": str(repo / ".dvc" / "site-cache")}



def tiny_repo(repo: Path, over: dict | None = None) -> Path:
    """The project's pipeline in ``repo`` on the built-in defaults merged with TINY (and
    ``over``), not the repository's params.yaml (which `make paper` rewrites)."""
    repo.mkdir(parents=True)
    for name in ("dvc.yaml", ".dvcignore", ".gitignore"):
        shutil.copy(ROOT / name, repo / name)
    (repo / ".dvc").mkdir()
    for name in ("config", ".gitignore"):
        shutil.copy(ROOT / ".dvc" / name, repo / ".dvc" / name)
    shutil.copytree(ROOT / "mlddpg", repo / "mlddpg", ignore=shutil.ignore_patterns("__pycache__"))
    params = _merge(_merge(_defaults(), TINY), over or {})
    (repo / "params.yaml").write_text(yaml.safe_dump(params, sort_keys=False))
    subprocess.run(["git", "init", "-q"], cwd=repo, check=True)
    return repo


def repro(repo: Path) -> tuple[set[str], set[str]]:
    """`dvc repro` in ``repo``: (stages that ran, stages skipped)."""
    r = subprocess.run([str(BIN / "dvc"), "repro"], cwd=repo, env=env_of(repo), capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    ran = set(re.findall(r"Running stage '([^']+)'", r.stdout))
    skipped = set(re.findall(r"Stage '([^']+)' didn't change, skipping", r.stdout))
    return ran, skipped
