"""`mlddpg collect` and `mlddpg export` composed: the ERD's settings and path resolved, then the
collection on a plant, a Minari import, or an ERD written as a Minari dataset."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mlddpg.build.requests import configured
from mlddpg.config.params import CollectConfig, Params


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


def run_collect(p: Params, plan: CollectPlan, eval_env: str | None, bar):
    """The ERD ``plan`` writes: collected on its plant with the OU policy (``bar(what, total)``: a
    progress context for the transitions), or the Minari dataset imported (``eval_env``: the env
    it is evaluated on, default its own); saved atomically. The ERD and its path."""
    from mlddpg.common.atomic import ensure_parent
    from mlddpg.data import erd

    out = ensure_parent(plan.out)
    if plan.minari is not None:
        from mlddpg.data.minari_io import import_dataset

        data = import_dataset(plan.minari, p, plan.config.seed, eval_env)
    else:
        from mlddpg.data import collect as collector
        from mlddpg.envs.make import make_builders

        c = plan.config
        make_builders(c.env, p)  # an env that cannot be built fails here, before the progress bar
        with bar(f"collect {c.env} seed {c.seed}", c.size) as advance:
            data = collector.collect(p, c.env, c.size, c.seed, progress=advance)
    erd.save(data, out)
    return data, out


def run_export(p: Params, minari: str, data: Path, obs: str, author: str | None,
               author_email: str | None):
    """The ERD at ``data`` written as Minari dataset ``minari`` (observations ``obs``): the ERD
    and where the dataset lies."""
    from mlddpg.build.inputs import load_prefix
    from mlddpg.data.minari_io import check_id, export_erd

    check_id(minari)
    whole = load_prefix(data, None, p)
    return whole, export_erd(whole, minari, obs, p, author, author_email)
