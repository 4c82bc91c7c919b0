"""What `mlddpg train --online` and `--replay` hand the trainer: the run, its source, layer 1.

The CLI only parses the options; this module loads the inputs (the ERD, the plant it records,
the online run folder). Everything that decides what a run learns from lives here, so it is a
code dependency of the pipeline's online stages: the starting data and the frozen action
scaling, the exploration, the model network's pre-training, and each replay seed's own data.
The method is docs/method.md, "Learning online".
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from mlddpg.build.inputs import load_prefix
from mlddpg.build.offline_run import Built, learner_settings, plant_of, run_fields
from mlddpg.common.errors import DataError, UserError
from mlddpg.common.noise import centre_half
from mlddpg.common.schema import to_dict
from mlddpg.common.seeding import parse_seeds
from mlddpg.config.algorithms import algorithm
from mlddpg.config.observation_types import OBS_TYPES, check
from mlddpg.config.params import Params, TrainConfig, TrainDefaults
from mlddpg.data import collect as collecting
from mlddpg.data import erd as erd_mod
from mlddpg.data.online_data import Collector, SeedData
from mlddpg.envs.make import make_builders, make_task, plant, plant_config
from mlddpg.learn import online_learning as online
from mlddpg.learn import pretrain
from mlddpg.learn.policy_file import load_policy
from mlddpg.learn.trainer import Run
from mlddpg.runs import layout
from mlddpg.runs.spec import RunSpec, read_run_json


def _algorithm(name: str, how: str, obs: str, c: TrainConfig):
    algo = algorithm(name)
    if algo.layer1 == "random":
        raise UserError(f"{how} trains ddpg or mlddpg, not {name}")
    if c.layer1_mode != "frozen":
        raise UserError(f"{how} keeps the paper's layer-1 mode; --layer1-mode {c.layer1_mode} "
                        "learns from a fixed ERD")
    check(obs, f"{how} learns from observations: --obs", OBS_TYPES)
    return algo


def source_over(p: Params, data: SeedData, collector, obs: str, mean, std, algo,
                objective: str) -> online.OnlineSource:
    """The trainer's source over per-seed data: ML-DDPG's model network built and pre-trained
    (``pretrain.steps``) on the data so far; it keeps learning only while collecting."""
    model = None
    if algo.layer1 == "pretrained":
        pretrain.one_step_objective(objective, "online runs pre-train on their growing data")
        model = pretrain.build_model(len(data.seeds), data.arrays[f"obs_{obs}"].shape[2],
                                     data.arrays["action"].shape[2], p.network, data.seeds, objective)
    o = p.online
    source = online.OnlineSource(data, collector, obs, mean, std, model, p.pretrain,
                                 o.model_steps if collector is not None else 0, o.model_sync)
    if model is not None:
        if p.network.data_stats:
            model.state.start_stats(source.obs)
        source.fit_model(p.pretrain.steps)
    return source


def warmup_data(p: Params, env: str, seeds, warmup: int, capacity: int, task):
    """Each seed's own ``warmup`` steps of the collection's OU policy (the first ``warmup``
    transitions `mlddpg collect --seed SEED` stores), and that policy's stationary mean and std
    on ``task``'s action range as the frozen action scaling (the same for every seed)."""
    erds = [collecting.collect(p, env, warmup, s) for s in seeds]
    centre, half = centre_half(task.action_low, task.action_high, task.action_dim)
    return SeedData.from_erds(erds, seeds, capacity), centre, \
        plant_config(p, env).ou.std_fraction * half


def online_run(p: Params, d: TrainDefaults, c: TrainConfig, env: str, start_erd, run_params: Params,
               data_name: str | None, warmup: int | None, objective: str) -> Built:
    """`mlddpg train --online` on plant ``env``: from ``start_erd`` (an ERD prefix of that
    plant, every seed; its own scaling) or from each seed's warm-up."""
    seeds, o = parse_seeds(d.seeds), p.online
    algo = _algorithm(d.algo, "--online", d.obs, c)
    warmup = o.warmup if warmup is None else warmup
    cfg = plant_config(run_params, plant(env).name)  # a registered plant or a Gymnasium id
    tasks = [make_task(env, run_params, "train") for _ in seeds]
    builders = [make_builders(env, run_params) for _ in seeds]
    if start_erd is not None:
        start = SeedData.from_erds([start_erd], seeds, start_erd.size + c.steps)
        mean, std = np.asarray(start_erd.action_mean), np.asarray(start_erd.action_std)
    else:
        start, mean, std = warmup_data(p, env, seeds, warmup, warmup + c.steps, tasks[0])
    collector = Collector(tasks, builders, seeds, start, cfg.ou.theta,
                                 o.noise_fraction or cfg.ou.std_fraction)
    source = source_over(p, start, collector, d.obs, mean, std, algo, objective)
    pretrained = source.model is not None
    spec = RunSpec(env, d.algo, d.obs, seeds, data_name or f"warmup:{warmup}", start.n, None,
                   objective if pretrained else None)
    run = Run(spec, c, p.network, to_dict(cfg), online=to_dict(o) | {"warmup": warmup},
              learner_settings=learner_settings(p, c.learner))
    return Built(run, run_params, source, source.layer1() if pretrained else None,
                 run_fields(env, d.obs, "online", d.algo, spec.objective, c.learner))


def replay_erds(run_dir: Path, info: dict, seeds: list[int]) -> list:
    """Each requested seed's data of online run ``run_dir``, checked against its run.json: a
    seed it ran, and as many transitions as it ended with (a folder reused by another run
    would otherwise hand over stale data)."""
    missing = [s for s in seeds if s not in info["seeds"]]
    if missing:
        raise UserError(f"{run_dir} ran seeds {info['seeds']}, not {missing[0]}")
    n = int(info["size"]) + int(info["steps"])
    erds = [erd_mod.load(run_dir / f"data-s{s}.npz") for s in seeds]
    for s, e in zip(seeds, erds):
        if e.size != n or e.meta.get("seed") != s:
            raise DataError(f"{run_dir}/data-s{s}.npz holds {e.size} transitions of seed "
                            f"{e.meta.get('seed')}; the run ended with {n} of seed {s}")
    return erds


def replay_run(p: Params, d: TrainDefaults, c: TrainConfig, run_dir: Path, erds: list,
               run_params: Params, seeds: list[int], obs: str, objective: str) -> Built:
    """`mlddpg train --replay RUN`: offline learning, seed k on the data that online run RUN's
    seed k collected (``erds``, from ``replay_erds``), with RUN's frozen action scaling."""
    algo = _algorithm(d.algo, "--replay", obs, c)
    pol = load_policy(run_dir)
    data = SeedData.from_erds(erds, seeds, erds[0].size)
    source = source_over(p, data, None, obs, pol.action_mean, pol.action_std, algo, objective)
    pretrained = source.model is not None
    env = erds[0].meta["env"]
    spec = RunSpec(env, d.algo, obs, tuple(seeds), str(run_dir / "data-s{seed}.npz"), data.n,
                   None, objective if pretrained else None)
    scaling = {"action_mean": np.asarray(pol.action_mean).tolist(),
               "action_std": np.asarray(pol.action_std).tolist()}
    run = Run(spec, c, p.network, to_dict(plant_config(run_params, plant(env).name)),
              online={"replay_of": str(run_dir)} | scaling,
              learner_settings=learner_settings(p, c.learner))
    return Built(run, run_params, source, source.layer1() if pretrained else None,
                 run_fields(env, obs, "replay", d.algo, spec.objective, c.learner))


def replay_steps(c: TrainConfig, info: dict, steps: int | None) -> TrainConfig:
    """A replay learns for as many steps as its online run did unless --steps says otherwise."""
    return c if steps is not None else replace(c, steps=int(info["steps"]))


def online_from(p: Params, d: TrainDefaults, c: TrainConfig, env: str | None, data: Path | None,
                warmup: int | None, objective: str) -> Built:
    """`mlddpg train --online`: from the given ERD prefix (its plant) or a warm-up on ``env``."""
    if data is None:
        return online_run(p, d, c, env or p.collect.env, None, p, None, warmup, objective)
    erd_ = load_prefix(data, d.size, p)
    return online_run(p, d, c, erd_.meta["env"], erd_, plant_of(p, erd_, data, False), str(data),
                      warmup, objective)


def replay_from(p: Params, d: TrainDefaults, c: TrainConfig, run_dir: Path, seeds: str | None,
                obs: str | None, steps: int | None, objective: str) -> Built:
    """`mlddpg train --replay RUN`: RUN's seeds and obs unless given, its data's plant."""
    info = read_run_json(run_dir / layout.RUN)
    if "online" not in info or "replay_of" in info["online"]:
        raise UserError(f"{run_dir} is no `mlddpg train --online` run (--replay learns offline "
                        "on the data an online run collected)")
    seed_list = parse_seeds(seeds) if seeds else list(info["seeds"])
    erds = replay_erds(run_dir, info, seed_list)
    run_params = plant_of(p, erds[0], run_dir / f"data-s{seed_list[0]}.npz", False)
    return replay_run(p, d, replay_steps(c, info, steps), run_dir, erds, run_params, seed_list,
                      obs or info["obs_type"], objective)
