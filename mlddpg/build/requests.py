"""What a command was asked, and every decision its command line leaves open.

The CLI parses its options into a request (None: not given) and hands it to ``build``, which
resolves each default (the params file's, the objective, the paths) and composes the command:
here `mlddpg pretrain` and `mlddpg collect`, `mlddpg train` in ``build.train_command`` (its
composition reaches the trainer and the plants, which these two commands never load).
``config`` is the only validator: ``configured`` applies the command line's values to a config
section and lets its dataclass check them, and its one-line error names the option that set the
field (``command_params.FLAGS``), not the params key.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from mlddpg.build.command_params import FLAGS
from mlddpg.common.errors import ConfigError
from mlddpg.config.params import (
    CollectConfig,
    Params,
    PretrainConfig,
    PretrainDefaults,
)


def configured(cfg, command: str, **given):
    """``cfg`` with every value given on ``command``'s command line (None: not given), validated
    by its dataclass; an error names the option (``--steps``), not the key (``train.steps``)."""
    given = {k: v for k, v in given.items() if v is not None}
    try:
        return dataclasses.replace(cfg, **given)
    except ConfigError as exc:
        message = str(exc)
        for flag, key in FLAGS.get(command, {}).items():
            if key.split(".", 1)[1] in given:
                message = message.replace(key, flag)
        raise ConfigError(message) from None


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


@dataclass(frozen=True)
class CollectPlan:
    """What `mlddpg collect` writes: its settings, the Minari dataset it imports (None: it
    collects on ``config.env``) and the ERD file."""

    config: CollectConfig
    minari: str | None
    out: Path


def collect_plan(p: Params, env: str | None, size: int | None, seed: int | None, out: Path | None,
                 minari: str | None) -> CollectPlan:
    """Every default of `mlddpg collect` resolved: ``collect.env`` spelled ``minari:ID`` (the
    pipeline's way) imports that dataset; the path is ``collect.out`` filled with the plant (or
    ``minari-ID``) and the seed."""
    from mlddpg.config.plants import file_safe

    c = configured(p.collect, "collect", env=env, size=size, seed=seed,
                   out=None if out is None else str(out))
    if minari is None and c.env.startswith("minari:"):
        minari = c.env.removeprefix("minari:")
    name = file_safe(c.env) if minari is None else "minari-" + file_safe(minari)
    return CollectPlan(c, minari, Path(str(c.out).format(env=name, seed=c.seed)))
