"""`mlddpg collect` (an ERD from the OU random policy, or a Minari import) and `mlddpg export`
(an ERD as a Minari dataset)."""

from __future__ import annotations

from pathlib import Path

import typer

from mlddpg.cli.app import ParamsOpt, app, err, load_params, user_errors
from mlddpg.cli.help import default
from mlddpg.config.plants import PLANTS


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
    from mlddpg.build.collect_command import collect_plan, run_collect
    from mlddpg.cli.progress import progress_bar

    p = load_params(params)
    plan = collect_plan(p, env, size, seed, out, minari)
    data, out = run_collect(p, plan, eval_env,
                            bar=lambda what, total: progress_bar(what, total, "transitions"))
    if plan.minari is None:
        err.print(f"wrote {out}: {data.size} transitions, {data.meta['episodes']} episodes")
        return
    note = "" if data.meta.get("evaluation", True) else "; it names no env: training runs with evaluation off"
    err.print(f"wrote {out}: {data.size} transitions, {data.meta['episodes']} episodes of Minari "
              f"dataset {plan.minari} (plant {data.meta['env']}){note}")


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
    from mlddpg.build.collect_command import run_export
    from mlddpg.cli.app import checked_obs

    obs = checked_obs(obs)
    whole, where = run_export(load_params(params), minari, data, obs, author, author_email)
    err.print(f"wrote Minari dataset {minari} ({whole.size} transitions, o_{obs}) at {where}")
