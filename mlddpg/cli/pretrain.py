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
    override,
    seeds_opt,
    template,
    threads_for,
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
    from mlddpg.build.inputs import load_prefix
    from mlddpg.cli.progress import progress_bar
    from mlddpg.common.atomic import ensure_parent
    from mlddpg.common.seeding import parse_seeds
    from mlddpg.config.algorithms import objective_suffix
    from mlddpg.config.plants import file_safe
    from mlddpg.learn import pretrain as pre

    p = load_params(params)
    d = override(p.pretrain_defaults, obs=checked_obs(obs), size=size, seeds=seeds)
    c = override(p.pretrain, steps=steps, objective=checked_objective(objective),
                 threads=threads_for(threads))
    parse_seeds(d.seeds)  # bad seeds fail before the ERD loads
    data = Path(data or d.data)
    whole = load_prefix(data, None, p)
    erd_ = whole.prefix(d.size)
    out = ensure_parent(out or template(d.out, env=file_safe(erd_.meta["env"]), obs=d.obs,
                                        size=d.size, objective=objective_suffix(c.objective)))
    with progress_bar(f"pretrain {c.objective} {d.obs} {d.size} seeds {d.seeds}", c.steps,
                      "steps") as advance:
        result = pre.fit_and_save(whole, d, c, p.network, out, str(data), progress=advance)
    last = result.curve[result.curve[:, 0] == result.curve[:, 0].max(), 2]
    err.print(f"wrote {out} (final {c.objective} loss, mean over seeds, {last.mean():.4g}) and "
              f"{pre.loss_curve_path(out)}")
