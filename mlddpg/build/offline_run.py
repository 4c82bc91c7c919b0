"""What `mlddpg train` hands the trainer for offline learning on a fixed ERD prefix: the run
(its identity, hyperparameters and plant), its transitions, its layer 1, and the learning
curve's evaluator. Every choice here decides what a run learns, so the train stages depend on
this module (``mlddpg.pipeline.deps``)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path

from mlddpg.build.inputs import pretrain_hint
from mlddpg.common.errors import DataError, UserError
from mlddpg.common.schema import to_dict
from mlddpg.common.seeding import parse_seeds
from mlddpg.common.threads import EVALUATION_THREADS
from mlddpg.config.algorithms import algorithm, mode_suffix, objective_suffix
from mlddpg.config.learners import learner, learner_suffix
from mlddpg.config.params import Params, TrainConfig, TrainDefaults
from mlddpg.config.plants import file_safe, plant
from mlddpg.data.erd import ERD
from mlddpg.data.replay import Transitions
from mlddpg.envs.make import plant_config, plant_differences, with_plant
from mlddpg.evaluate.during_training import CurveEvaluator, NoEvaluation
from mlddpg.learn import auxiliary, layer1, pretrain
from mlddpg.learn.trainer import Run
from mlddpg.runs.spec import RunSpec


@dataclass
class Built:
    """A run ready for ``learn.trainer.train``; ``params`` carry the plant its data came from."""

    run: Run
    params: Params
    source: object             # data.replay.Transitions or learn.online_learning.OnlineSource
    layer1: dict | None
    fields: dict               # the run folder template's fields (train.out)
    evaluation: bool = True    # False: the data name no env to evaluate on
    attach: Callable | None = None  # layer-1 mode auxiliary: learner -> learner (learn/auxiliary.py)


def run_fields(env: str, obs: str, size, algo: str, objective: str | None,
               learner_name: str | None = None, mode: str = "frozen") -> dict:
    """The fields of the run folder template (``train.out``)."""
    return dict(env=file_safe(env), obs=obs, size=size, algo=algo,
                objective=objective_suffix(objective), learner=learner_suffix(learner_name),
                mode=mode_suffix(mode))


def learner_settings(p: Params, name: str) -> dict:
    """The params sections learner ``name`` reads (recorded with the run): {} for DDPG."""
    return {s: to_dict(getattr(p, s)) for s in learner(name).sections}


def plant_of(p: Params, erd_: ERD, data: Path, allow: bool) -> Params:
    """The run's plant is the one its ERD recorded; ``params`` must agree unless ``allow``."""
    env = erd_.meta["env"]
    diff = plant_differences(p, env, erd_.meta["env_params"])
    if diff and not allow:
        raise UserError(f"{data} was collected on another plant than the params file's: "
                        + "; ".join(diff) + " (--plant-mismatch-ok trains on the data's plant)")
    return with_plant(p, env, erd_.meta["env_params"])


def offline_run(p: Params, d: TrainDefaults, c: TrainConfig, erd_: ERD, data: Path,
                model: Path | None, allow_plant: bool, objective: str | None) -> Built:
    """`mlddpg train` on ``erd_`` (the prefix of ``d.size`` transitions of file ``data``): the
    plant the ERD recorded, the layer 1 that ``d.algo`` starts from (``learn.layer1``).
    ``objective`` None: the one an explicit ``model`` records, else ``pretrain.objective``."""
    if objective is None:
        explicit = model is not None and Path(model).is_file()
        objective = pretrain.model_objective(pretrain.load(model)) if explicit else p.pretrain.objective
    seed_list, algo = parse_seeds(d.seeds), algorithm(d.algo)
    env = erd_.meta["env"]
    run_params = plant_of(p, erd_, data, allow_plant)
    pretrained, aux = algo.layer1 == "pretrained", c.layer1_mode == "auxiliary"
    named = objective if pretrained or aux else None
    fields = run_fields(env, d.obs, d.size, d.algo, named, c.learner, c.layer1_mode)
    model_path = Path(model or str(d.model).format(**fields)) if pretrained else None
    if model_path is not None and not model_path.is_file():
        raise DataError(f"{model_path}: model file not found; "
                        + pretrain_hint(model_path, data, d.obs, d.size, d.seeds, objective))
    req = layer1.Layer1Request(erd_, d.obs, seed_list, p.network, model_path, objective)
    weights = layer1.weights(algo.layer1, req)
    spec = RunSpec(env, d.algo, d.obs, seed_list, str(data), d.size,
                   None if model_path is None else str(model_path), named)
    run = Run(spec, c, p.network, to_dict(plant_config(run_params, plant(env).name)),
              learner_settings=learner_settings(p, c.learner))
    tr = Transitions.from_erd(erd_, d.obs)
    attach = auxiliary_attach(p, c, algo.layer1, objective, model_path, seed_list, tr) if aux else None
    return Built(run, run_params, tr, None if aux else weights, fields,
                 evaluation=erd_.meta.get("evaluation", True), attach=attach)


def auxiliary_attach(p: Params, c: TrainConfig, kind: str, objective: str, model_path: Path | None,
                     seeds: list[int], tr: Transitions) -> Callable:
    """Layer-1 mode auxiliary: the objective's model network (pre-trained from the model file
    for ``pretrained``, fresh for ``learned``) and how it joins the learner (``auxiliary.attach``);
    a random frozen layer cannot keep learning (one line, exit 2)."""
    if kind == "random":
        raise UserError("--layer1-mode auxiliary keeps layer 1 learning: --algo ddpg (a fresh layer) "
                        "or mlddpg (the pre-trained one), not mlddpg-random")
    obj = pretrain.one_step_objective(objective, "--layer1-mode auxiliary trains it on the "
                                      "learning step's own mini-batch")
    blob = pretrain.load(model_path) if kind == "pretrained" else None
    model = auxiliary.model_network(objective, len(seeds), tr.obs.shape[1], tr.action_dim(),
                                    p.network, seeds, blob)
    return partial(auxiliary.attach, model=model, objective=obj, cfg=c, pcfg=p.pretrain,
                   pretrained=blob is not None)


def curve_evaluator(b: Built):
    """The learning curve's evaluator: greedy rollouts on the run's plant (``NoEvaluation``
    where the data name no env)."""
    if not b.evaluation:
        return NoEvaluation()
    run, c = b.run, b.run.train
    return CurveEvaluator(run.spec.env, b.params, run.spec.obs_type, run.spec.seeds,
                          b.source.action_mean, b.source.action_std, c.gamma, c.saturation_bound,
                          workers=c.eval_workers, threads=EVALUATION_THREADS)
