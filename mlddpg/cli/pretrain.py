"""`mlddpg pretrain`: the model network fitted with L_m (ML-DDPG step 1) or another layer-1
objective, seeds as a batch."""

from __future__ import annotations

from pathlib import Path

import typer

from mlddpg.cli.app import (
    ParamsOpt,
    app,
    checked_objective,
    checked_obs,
    err,
    load_params,
    obs_opt,
    seeds_opt,
    threads_opt,
    user_errors,
)
from mlddpg.cli.help import default
from mlddpg.config.algorithms import OBJECTIVE_NAMES


@app.command()
@user_errors
def pretrain(
    data: Path | None = typer.Option(None, help=default("ERD .npz", "pretrain_defaults.data")),
    obs: str | None = obs_opt("pretrain_defaults"),
    size: int | None = typer.Option(None, help=default("ERD prefix size", "pretrain_defaults.size")),
    seeds: str | None = seeds_opt("pretrain_defaults"),
    steps: int | None = typer.Option(None, help=default("pre-training steps M", "pretrain.steps")),
    objective: str | None = typer.Option(None, help=default(" | ".join(OBJECTIVE_NAMES)
                                                            + " (layer 1's pre-training loss)",
                                                            "pretrain.objective")),
    out: Path | None = typer.Option(None, help=default("output model .pt (loss curve beside it)",
                                                       "pretrain_defaults.out")),
    threads: int | None = threads_opt("pretrain"),
    params: Path = ParamsOpt,
) -> None:
    """Pre-train the model network with L_m (ML-DDPG step 1)."""
    from mlddpg.build.pretrain_command import PretrainRequest, pretrain_plan, run_pretrain
    from mlddpg.cli.progress import progress_bar

    p = load_params(params)
    plan = pretrain_plan(p, PretrainRequest(data, checked_obs(obs), size, seeds, steps,
                                            checked_objective(objective), out, threads))
    d, c = plan.defaults, plan.config
    with progress_bar(f"pretrain {c.objective} {d.obs} {d.size} seeds {d.seeds}", c.steps,
                      "steps") as advance:
        result, out, curve = run_pretrain(p, plan, progress=advance)
    last = result.curve[result.curve[:, 0] == result.curve[:, 0].max(), 2]
    err.print(f"wrote {out} (final {c.objective} loss, mean over seeds, {last.mean():.4g}) and {curve}")
