"""`mlddpg pretrain` composed: its request, every default its command line leaves open (the
data, the prefix, the objective, the model's path) and the fit."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mlddpg.build.requests import configured
from mlddpg.config.params import Params, PretrainConfig, PretrainDefaults


@dataclass(frozen=True)
class PretrainRequest:
    """`mlddpg pretrain`'s command line; None where an option was not given."""

    data: Path | None = None
    obs: str | None = None
    size: int | None = None
    seeds: str | None = None
    steps: int | None = None
    objective: str | None = None
    out: Path | None = None
    threads: int | None = None


@dataclass(frozen=True)
class PretrainPlan:
    """What `mlddpg pretrain` fits: its selections and settings, the whole ERD it reads (the
    held-out episodes after the prefix too), that ERD's path and the model file it writes."""

    defaults: PretrainDefaults
    config: PretrainConfig
    erd: object          # data.erd.ERD, whole
    data: Path
    out: Path


def pretrain_plan(p: Params, r: PretrainRequest) -> PretrainPlan:
    """Every default of `mlddpg pretrain` resolved: the data, the prefix, the model's path
    (``pretrain.out`` filled with the ERD's plant, the prefix and the objective)."""
    from mlddpg.build.inputs import load_prefix
    from mlddpg.common.seeding import parse_seeds
    from mlddpg.config.algorithms import objective_suffix
    from mlddpg.config.plants import file_safe

    d = configured(p.pretrain_defaults, "pretrain", obs=r.obs, size=r.size, seeds=r.seeds)
    c = configured(p.pretrain, "pretrain", steps=r.steps, objective=r.objective, threads=r.threads)
    parse_seeds(d.seeds)  # bad seeds fail before the ERD loads
    data = Path(r.data or d.data)
    whole = load_prefix(data, None, p)
    env = whole.prefix(d.size).meta["env"]
    out = Path(r.out or str(d.out).format(env=file_safe(env), obs=d.obs, size=d.size,
                                          objective=objective_suffix(c.objective)))
    return PretrainPlan(d, c, whole, data, out)


def run_pretrain(p: Params, plan: PretrainPlan, progress=None):
    """Fit ``plan``'s model and write it (``learn.pretrain.fit_and_save``): the fit's result and
    the paths of the model file and its loss curve."""
    from mlddpg.common.atomic import ensure_parent
    from mlddpg.learn import pretrain as pre

    out = ensure_parent(plan.out)
    result = pre.fit_and_save(plan.erd, plan.defaults, plan.config, p.network, out, str(plan.data),
                              progress=progress)
    return result, out, pre.loss_curve_path(out)
