"""`mlddpg collect` (an ERD from the OU random policy, or a Minari import) and `mlddpg export`
(an ERD as a Minari dataset)."""

from __future__ import annotations

from pathlib import Path

import typer

from mlddpg.cli.app import ParamsOpt, app, err, load_params, user_errors
from mlddpg.cli.help import default
from mlddpg.config.plants import PLANTS


def _collect_plant(p, c, out: Path) -> None:
    from mlddpg.cli.progress import progress_bar
    from mlddpg.data import collect as collector
    from mlddpg.data import erd
    from mlddpg.envs.make import make_builders

    make_builders(c.env, p)  # an env that cannot be built fails here, before the progress bar
    with progress_bar(f"collect {c.env} seed {c.seed}", c.size, "transitions") as advance:
        data = collector.collect(p, c.env, c.size, c.seed, progress=advance)
    erd.save(data, out)
    err.print(f"wrote {out}: {data.size} transitions, {data.meta['episodes']} episodes")


def _collect_minari(p, dataset: str, seed: int, eval_env: str | None, out: Path) -> None:
    from mlddpg.data import erd
    from mlddpg.data.minari_io import import_dataset

    data = import_dataset(dataset, p, seed, eval_env)
    erd.save(data, out)
    note = "" if data.meta.get("evaluation", True) else "; it names no env: training runs with evaluation off"
    err.print(f"wrote {out}: {data.size} transitions, {data.meta['episodes']} episodes of Minari "
              f"dataset {dataset} (plant {data.meta['env']}){note}")


@app.command()
@user_errors
def collect(
    env: str | None = typer.Option(None, help=default(f"benchmark: {' | '.join(PLANTS)} or any Gymnasium id "
                                                      "with Box actions (e.g. Pendulum-v1)", "collect.env")),
    size: int | None = typer.Option(None, help=default("number of transitions", "collect.size")),
    seed: int | None = typer.Option(None, help=default("seed of every random stream", "collect.seed")),
    out: Path | None = typer.Option(None, help=default("output .npz", "collect.out")),
    minari: str | None = typer.Option(None, help="import this whole local Minari dataset "
                                      "instead of collecting (found through MINARI_DATASETS_PATH; "
                                      "also --env minari:ID; --size does not apply)"),
    eval_env: str | None = typer.Option(None, help="with --minari: evaluate on this env id "
                                        "(default: the dataset's own env)"),
    params: Path = ParamsOpt,
) -> None:
    """Collect an Experience Replay Database with the Ornstein-Uhlenbeck random policy (or
    import a Minari dataset as one)."""
    from mlddpg.build.requests import collect_plan
    from mlddpg.common.atomic import ensure_parent

    p = load_params(params)
    plan = collect_plan(p, env, size, seed, out, minari)
    out = ensure_parent(plan.out)
    if plan.minari is not None:
        return _collect_minari(p, plan.minari, plan.config.seed, eval_env, out)
    _collect_plant(p, plan.config, out)


@app.command()
@user_errors
def export(
    minari: str = typer.Option(..., help="the Minari dataset id to write, e.g. me/pendulum-ou-v0"),
    data: Path = typer.Option(..., help="ERD .npz"),
    obs: str = typer.Option("state", help="observation type the dataset holds: state | unrelated "
                            "| redundant"),
    author: str | None = typer.Option(None, help="the dataset's author (Minari metadata)"),
    author_email: str | None = typer.Option(None, help="the author's contact (Minari metadata)"),
    params: Path = ParamsOpt,
) -> None:
    """Write an ERD as a Minari dataset (under MINARI_DATASETS_PATH) that `collect --minari`
    imports back as the same ERD, evaluated on its own plant."""
    from mlddpg.build.inputs import load_prefix
    from mlddpg.cli.app import checked_obs
    from mlddpg.data.minari_io import check_id, export_erd

    p = load_params(params)
    obs = checked_obs(obs)
    check_id(minari)
    erd_ = load_prefix(data, None, p)
    where = export_erd(erd_, minari, obs, p, author, author_email)
    err.print(f"wrote Minari dataset {minari} ({erd_.size} transitions, o_{obs}) at {where}")
