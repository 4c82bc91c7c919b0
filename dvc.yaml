# The whole experiment: collect -> pretrain -> ddpg / mlddpg -> eval -> report over params.yaml's
# grid (benchmark x observation type x ERD size x algorithm); the seeds of grid.seeds are a batch
# dimension inside each stage.
# Code deps: each stage lists every module its command can run, derived from the import graph
# by mlddpg/pipeline/deps.py (a subpackage it needs whole as its folder; mlddpg/envs always whole);
# tests/test_dvc_deps.py fails when a stage misses one. Params the same way: each stage lists
# every params.yaml key its `mlddpg` calls read and their command lines do not set
# (mlddpg/build/command_params.py); the entries of other sections (the plant, the grids' values)
# are written by hand. Regenerate both with `python -m mlddpg.pipeline.deps --write`. Nothing is
# exempt. The paper's grid pins `--learner ddpg --layer1-mode frozen`, so its folder names stay true.
# The eval stages write their Rerun recording to data/recordings/NAME.rrd, beside its PNG; the
# .rrd is not a DVC output: Rerun stamps its chunks with time-based ids, so its bytes differ on
# every write and no lock could promise them (docs/reliability.md). No stage reads that folder.
stages:
  collect:
    matrix:
      env: [arm2]
    cmd: mlddpg collect --env ${item.env} --out data/erd/${item.env}-s${collect.seed}.npz
    deps:
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/collect_command.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/collect.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/minari_io.py
      - mlddpg/envs
    params:
      - ${item.env}
      - collect.seed
      - collect.size
    outs:
      - data/erd/${item.env}-s${collect.seed}.npz

  pretrain:
    matrix:
      env: [arm2]
      obs: ${grid.obs}
      size: ${grid.size}
    cmd: >-
      mlddpg pretrain --data data/erd/${item.env}-s${collect.seed}.npz --obs ${item.obs}
      --size ${item.size} --seeds ${grid.seeds}
      --out data/models/${item.env}-${item.obs}-${item.size}.pt
    deps:
      - data/erd/${item.env}-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/pretrain_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/pretrain.py
      - mlddpg/cli/progress.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/common/threads.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/pretrain.py
    params:
      - grid.seeds
      - network
      - pretrain.batch_size
      - pretrain.ema
      - pretrain.horizon
      - pretrain.log_interval
      - pretrain.lr
      - pretrain.objective
      - pretrain.reward_weight
      - pretrain.steps
      - pretrain.target_gradient
      - pretrain.threads
    outs:
      - data/models/${item.env}-${item.obs}-${item.size}.pt
    plots:
      - data/models/${item.env}-${item.obs}-${item.size}.loss.csv:
          x: step
          y: loss

  ddpg:
    matrix:
      env: [arm2]
      obs: ${grid.obs}
      size: ${grid.size}
    cmd: >-
      mlddpg train --algo ddpg --data data/erd/${item.env}-s${collect.seed}.npz --obs ${item.obs}
      --learner ddpg --layer1-mode frozen
      --size ${item.size} --seeds ${grid.seeds}
      --out data/runs/${item.env}-${item.obs}-${item.size}-ddpg
    deps:
      - data/erd/${item.env}-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - grid.seeds
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.tau
      - train.threads
    outs:
      - data/runs/${item.env}-${item.obs}-${item.size}-ddpg/policy.pt
      - data/runs/${item.env}-${item.obs}-${item.size}-ddpg/checkpoint.pt
      - data/runs/${item.env}-${item.obs}-${item.size}-ddpg/run.json
    plots:
      - data/runs/${item.env}-${item.obs}-${item.size}-ddpg/curve.csv:
          x: step
          y: return

  mlddpg:
    matrix:
      env: [arm2]
      obs: ${grid.obs}
      size: ${grid.size}
    cmd: >-
      mlddpg train --algo mlddpg --data data/erd/${item.env}-s${collect.seed}.npz --obs ${item.obs}
      --learner ddpg --layer1-mode frozen
      --size ${item.size} --seeds ${grid.seeds}
      --model data/models/${item.env}-${item.obs}-${item.size}.pt
      --out data/runs/${item.env}-${item.obs}-${item.size}-mlddpg
    deps:
      - data/erd/${item.env}-s${collect.seed}.npz
      - data/models/${item.env}-${item.obs}-${item.size}.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - grid.seeds
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.tau
      - train.threads
    outs:
      - data/runs/${item.env}-${item.obs}-${item.size}-mlddpg/policy.pt
      - data/runs/${item.env}-${item.obs}-${item.size}-mlddpg/checkpoint.pt
      - data/runs/${item.env}-${item.obs}-${item.size}-mlddpg/run.json
    plots:
      - data/runs/${item.env}-${item.obs}-${item.size}-mlddpg/curve.csv:
          x: step
          y: return

  eval:
    matrix:
      env: [arm2]
      obs: ${grid.obs}
      size: ${grid.size}
      algo: ${grid.algo}
    cmd: >-
      mlddpg eval data/runs/${item.env}-${item.obs}-${item.size}-${item.algo}
      --out data/eval/${item.env}-${item.obs}-${item.size}-${item.algo}
      --rrd data/recordings/${item.env}-${item.obs}-${item.size}-${item.algo}.rrd
    deps:
      - data/runs/${item.env}-${item.obs}-${item.size}-${item.algo}/policy.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/evaluate_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/evaluate.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/final.py
      - mlddpg/evaluate/fqe.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/fqe_run.py
      - mlddpg/evaluate/fqe_truth.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/recording.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/auxiliary.py
      - mlddpg/learn/ddpg.py
      - mlddpg/learn/engine.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - eval
    metrics:
      - data/eval/${item.env}-${item.obs}-${item.size}-${item.algo}/eval.json
    plots:
      - data/eval/${item.env}-${item.obs}-${item.size}-${item.algo}/fig4.png
      - data/eval/${item.env}-${item.obs}-${item.size}-${item.algo}/representation.png
      - data/recordings/${item.env}-${item.obs}-${item.size}-${item.algo}.png

  # The octopus arm (docs/plants.md#the-octopus-arm): its own grid (one ERD size), steps and seeds.
  octopus-collect:
    cmd: >-
      mlddpg collect --env octopus --size ${octopus_grid.collect_size}
      --out data/erd/octopus-s${collect.seed}.npz
    deps:
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/collect_command.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/collect.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/minari_io.py
      - mlddpg/envs
    params:
      - octopus
      - octopus_grid.collect_size
      - collect.seed
    outs:
      - data/erd/octopus-s${collect.seed}.npz

  octopus-pretrain:
    matrix:
      env: [octopus]
      obs: ${octopus_grid.obs}
      size: ${octopus_grid.size}
    cmd: >-
      mlddpg pretrain --data data/erd/octopus-s${collect.seed}.npz --obs ${item.obs}
      --size ${item.size} --seeds ${octopus_grid.seeds}
      --out data/models/${item.env}-${item.obs}-${item.size}.pt
    deps:
      - data/erd/octopus-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/pretrain_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/pretrain.py
      - mlddpg/cli/progress.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/common/threads.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/pretrain.py
    params:
      - octopus_grid.seeds
      - network
      - pretrain.batch_size
      - pretrain.ema
      - pretrain.horizon
      - pretrain.log_interval
      - pretrain.lr
      - pretrain.objective
      - pretrain.reward_weight
      - pretrain.steps
      - pretrain.target_gradient
      - pretrain.threads
    outs:
      - data/models/${item.env}-${item.obs}-${item.size}.pt
    plots:
      - data/models/${item.env}-${item.obs}-${item.size}.loss.csv:
          x: step
          y: loss

  octopus-ddpg:
    matrix:
      env: [octopus]
      obs: ${octopus_grid.obs}
      size: ${octopus_grid.size}
    cmd: >-
      mlddpg train --algo ddpg --data data/erd/octopus-s${collect.seed}.npz --obs ${item.obs}
      --learner ddpg --layer1-mode frozen
      --size ${item.size} --seeds ${octopus_grid.seeds} --steps ${octopus_grid.steps}
      --out data/runs/${item.env}-${item.obs}-${item.size}-ddpg
    deps:
      - data/erd/octopus-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - octopus_grid.seeds
      - octopus_grid.steps
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.tau
      - train.threads
    outs:
      - data/runs/${item.env}-${item.obs}-${item.size}-ddpg/policy.pt
      - data/runs/${item.env}-${item.obs}-${item.size}-ddpg/checkpoint.pt
      - data/runs/${item.env}-${item.obs}-${item.size}-ddpg/run.json
    plots:
      - data/runs/${item.env}-${item.obs}-${item.size}-ddpg/curve.csv:
          x: step
          y: return

  octopus-mlddpg:
    matrix:
      env: [octopus]
      obs: ${octopus_grid.obs}
      size: ${octopus_grid.size}
    cmd: >-
      mlddpg train --algo mlddpg --data data/erd/octopus-s${collect.seed}.npz --obs ${item.obs}
      --learner ddpg --layer1-mode frozen
      --size ${item.size} --seeds ${octopus_grid.seeds}
      --model data/models/${item.env}-${item.obs}-${item.size}.pt --steps ${octopus_grid.steps}
      --out data/runs/${item.env}-${item.obs}-${item.size}-mlddpg
    deps:
      - data/erd/octopus-s${collect.seed}.npz
      - data/models/${item.env}-${item.obs}-${item.size}.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - octopus_grid.seeds
      - octopus_grid.steps
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.tau
      - train.threads
    outs:
      - data/runs/${item.env}-${item.obs}-${item.size}-mlddpg/policy.pt
      - data/runs/${item.env}-${item.obs}-${item.size}-mlddpg/checkpoint.pt
      - data/runs/${item.env}-${item.obs}-${item.size}-mlddpg/run.json
    plots:
      - data/runs/${item.env}-${item.obs}-${item.size}-mlddpg/curve.csv:
          x: step
          y: return

  octopus-eval:
    matrix:
      env: [octopus]
      obs: ${octopus_grid.obs}
      size: ${octopus_grid.size}
      algo: ${octopus_grid.algo}
    cmd: >-
      mlddpg eval data/runs/${item.env}-${item.obs}-${item.size}-${item.algo}
      --out data/eval/${item.env}-${item.obs}-${item.size}-${item.algo}
      --rrd data/recordings/${item.env}-${item.obs}-${item.size}-${item.algo}.rrd
    deps:
      - data/runs/${item.env}-${item.obs}-${item.size}-${item.algo}/policy.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/evaluate_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/evaluate.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/final.py
      - mlddpg/evaluate/fqe.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/fqe_run.py
      - mlddpg/evaluate/fqe_truth.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/recording.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/auxiliary.py
      - mlddpg/learn/ddpg.py
      - mlddpg/learn/engine.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - eval
    metrics:
      - data/eval/${item.env}-${item.obs}-${item.size}-${item.algo}/eval.json
    plots:
      - data/eval/${item.env}-${item.obs}-${item.size}-${item.algo}/fig4.png
      - data/eval/${item.env}-${item.obs}-${item.size}-${item.algo}/representation.png
      - data/recordings/${item.env}-${item.obs}-${item.size}-${item.algo}.png

  # Extra tasks (params.yaml ``tasks``): any Gymnasium id with Box actions, or
  # minari:DATASET_ID, through the same stages as the arm (both observation types, both
  # algorithms); outputs are named by each entry's file-safe ``name``.
  bench-collect:
    foreach: ${tasks}
    do:
      cmd: >-
        mlddpg collect --env ${item.env} --size ${item.size}
        --out data/erd/${item.name}-s${collect.seed}.npz
      deps:
        - mlddpg/__init__.py
        - mlddpg/build/__init__.py
        - mlddpg/build/collect_command.py
        - mlddpg/build/command_params.py
        - mlddpg/build/inputs.py
        - mlddpg/build/requests.py
        - mlddpg/cli/__init__.py
        - mlddpg/cli/app.py
        - mlddpg/cli/collect.py
        - mlddpg/cli/help.py
        - mlddpg/cli/progress.py
        - mlddpg/common/__init__.py
        - mlddpg/common/atomic.py
        - mlddpg/common/errors.py
        - mlddpg/common/interrupts.py
        - mlddpg/common/noise.py
        - mlddpg/common/schema.py
        - mlddpg/common/seeding.py
        - mlddpg/config/__init__.py
        - mlddpg/config/algorithms.py
        - mlddpg/config/grids.py
        - mlddpg/config/learners.py
        - mlddpg/config/member_keys.py
        - mlddpg/config/observation_types.py
        - mlddpg/config/params.py
        - mlddpg/config/plant_constants.py
        - mlddpg/config/plants.py
        - mlddpg/config/tuning.py
        - mlddpg/data/__init__.py
        - mlddpg/data/collect.py
        - mlddpg/data/erd.py
        - mlddpg/data/minari_io.py
        - mlddpg/envs
      params:
        - gym
        - tasks
        - collect.seed
      outs:
        - data/erd/${item.name}-s${collect.seed}.npz

  bench-pretrain:
    matrix:
      bench: ${tasks}
      obs: [unrelated, redundant]
    cmd: >-
      mlddpg pretrain --data data/erd/${item.bench.name}-s${collect.seed}.npz --obs ${item.obs}
      --size ${item.bench.size} --seeds ${item.bench.seeds}
      --out data/models/${item.bench.name}-${item.obs}-${item.bench.size}.pt
    deps:
      - data/erd/${item.bench.name}-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/pretrain_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/pretrain.py
      - mlddpg/cli/progress.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/common/threads.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/pretrain.py
    params:
      - tasks
      - network
      - pretrain.batch_size
      - pretrain.ema
      - pretrain.horizon
      - pretrain.log_interval
      - pretrain.lr
      - pretrain.objective
      - pretrain.reward_weight
      - pretrain.steps
      - pretrain.target_gradient
      - pretrain.threads
    outs:
      - data/models/${item.bench.name}-${item.obs}-${item.bench.size}.pt
    plots:
      - data/models/${item.bench.name}-${item.obs}-${item.bench.size}.loss.csv:
          x: step
          y: loss

  bench-ddpg:
    matrix:
      bench: ${tasks}
      obs: [unrelated, redundant]
    cmd: >-
      mlddpg train --algo ddpg --data data/erd/${item.bench.name}-s${collect.seed}.npz
      --learner ddpg --layer1-mode frozen
      --obs ${item.obs} --size ${item.bench.size} --seeds ${item.bench.seeds}
      --steps ${item.bench.steps}
      --out data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-ddpg
    deps:
      - data/erd/${item.bench.name}-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - gym
      - tasks
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.tau
      - train.threads
    outs:
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-ddpg/policy.pt
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-ddpg/checkpoint.pt
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-ddpg/run.json
    plots:
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-ddpg/curve.csv:
          x: step
          y: return

  bench-mlddpg:
    matrix:
      bench: ${tasks}
      obs: [unrelated, redundant]
    cmd: >-
      mlddpg train --algo mlddpg --data data/erd/${item.bench.name}-s${collect.seed}.npz
      --learner ddpg --layer1-mode frozen
      --obs ${item.obs} --size ${item.bench.size} --seeds ${item.bench.seeds}
      --model data/models/${item.bench.name}-${item.obs}-${item.bench.size}.pt
      --steps ${item.bench.steps}
      --out data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-mlddpg
    deps:
      - data/erd/${item.bench.name}-s${collect.seed}.npz
      - data/models/${item.bench.name}-${item.obs}-${item.bench.size}.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - gym
      - tasks
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.tau
      - train.threads
    outs:
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-mlddpg/policy.pt
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-mlddpg/checkpoint.pt
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-mlddpg/run.json
    plots:
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-mlddpg/curve.csv:
          x: step
          y: return

  bench-eval:
    matrix:
      bench: ${tasks}
      obs: [unrelated, redundant]
      algo: [ddpg, mlddpg]
    cmd: >-
      mlddpg eval data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}
      --out data/eval/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}
      --rrd data/recordings/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}.rrd
    deps:
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}/policy.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/evaluate_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/evaluate.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/final.py
      - mlddpg/evaluate/fqe.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/fqe_run.py
      - mlddpg/evaluate/fqe_truth.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/recording.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/auxiliary.py
      - mlddpg/learn/ddpg.py
      - mlddpg/learn/engine.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - gym
      - eval
    metrics:
      - data/eval/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}/eval.json
    plots:
      - data/eval/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}/fig4.png
      - data/eval/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}/representation.png
      - data/recordings/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}.png

  # The representation study (params.yaml ``representation``): ML-DDPG on a layer 1
  # pre-trained with each other objective (mlddpg/learn/objectives.py), and the random frozen layer,
  # on one ERD prefix of the arm; DDPG and ML-DDPG with the paper's L_m come from the grid.
  repr-pretrain:
    matrix:
      obs: ${representation.obs}
      objective: ${representation.objectives}
    cmd: >-
      mlddpg pretrain --data data/erd/arm2-s${collect.seed}.npz --obs ${item.obs}
      --size ${representation.size} --seeds ${grid.seeds} --objective ${item.objective}
      --out data/models/arm2-${item.obs}-${representation.size}-${item.objective}.pt
    deps:
      - data/erd/arm2-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/pretrain_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/pretrain.py
      - mlddpg/cli/progress.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/common/threads.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/pretrain.py
    params:
      - representation.size
      - grid.seeds
      - network
      - pretrain.batch_size
      - pretrain.ema
      - pretrain.horizon
      - pretrain.log_interval
      - pretrain.lr
      - pretrain.reward_weight
      - pretrain.steps
      - pretrain.target_gradient
      - pretrain.threads
    outs:
      - data/models/arm2-${item.obs}-${representation.size}-${item.objective}.pt
    plots:
      - data/models/arm2-${item.obs}-${representation.size}-${item.objective}.loss.csv:
          x: step
          y: loss

  repr-mlddpg:
    matrix:
      obs: ${representation.obs}
      objective: ${representation.objectives}
    cmd: >-
      mlddpg train --algo mlddpg --data data/erd/arm2-s${collect.seed}.npz --obs ${item.obs}
      --learner ddpg --layer1-mode frozen
      --size ${representation.size} --seeds ${grid.seeds} --objective ${item.objective}
      --model data/models/arm2-${item.obs}-${representation.size}-${item.objective}.pt
      --out data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}
    deps:
      - data/erd/arm2-s${collect.seed}.npz
      - data/models/arm2-${item.obs}-${representation.size}-${item.objective}.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - representation.size
      - grid.seeds
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.tau
      - train.threads
    outs:
      - data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}/policy.pt
      - data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}/checkpoint.pt
      - data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}/run.json
    plots:
      - data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}/curve.csv:
          x: step
          y: return

  repr-random:
    matrix:
      obs: ${representation.obs}
    cmd: >-
      mlddpg train --algo mlddpg-random --data data/erd/arm2-s${collect.seed}.npz --obs ${item.obs}
      --learner ddpg --layer1-mode frozen
      --size ${representation.size} --seeds ${grid.seeds}
      --out data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-random
    deps:
      - data/erd/arm2-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - representation.size
      - grid.seeds
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.tau
      - train.threads
    outs:
      - data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-random/policy.pt
      - data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-random/checkpoint.pt
      - data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-random/run.json
    plots:
      - data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-random/curve.csv:
          x: step
          y: return

  repr-eval:
    matrix:
      obs: ${representation.obs}
      objective: ${representation.objectives}
    cmd: >-
      mlddpg eval data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}
      --out data/representation/eval/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}
      --rrd data/recordings/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}.rrd
    deps:
      - data/representation/runs/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}/policy.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/evaluate_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/evaluate.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/final.py
      - mlddpg/evaluate/fqe.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/fqe_run.py
      - mlddpg/evaluate/fqe_truth.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/recording.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/auxiliary.py
      - mlddpg/learn/ddpg.py
      - mlddpg/learn/engine.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - eval
    metrics:
      - data/representation/eval/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}/eval.json
    plots:
      - data/representation/eval/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}/fig4.png
      - data/representation/eval/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}/representation.png
      - data/recordings/arm2-${item.obs}-${representation.size}-mlddpg-${item.objective}.png

  # Layer-1 mode auxiliary (params representation.auxiliary): DDPG whose layer 1 learns from the
  # critic's loss plus the objective's (docs/objectives.md), from a fresh layer, beside the rest.
  repr-aux:
    matrix:
      obs: ${representation.obs}
      objective: ${representation.auxiliary}
    cmd: >-
      mlddpg train --algo ddpg --layer1-mode auxiliary --data data/erd/arm2-s${collect.seed}.npz
      --learner ddpg
      --obs ${item.obs} --size ${representation.size} --seeds ${grid.seeds} --objective ${item.objective}
      --out data/representation/runs/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux
    deps:
      - data/erd/arm2-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - representation.size
      - grid.seeds
      - network
      - pretrain.ema
      - pretrain.lr
      - pretrain.reward_weight
      - pretrain.target_gradient
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.tau
      - train.threads
    outs:
      - data/representation/runs/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux/policy.pt
      - data/representation/runs/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux/checkpoint.pt
      - data/representation/runs/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux/run.json
    plots:
      - data/representation/runs/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux/curve.csv:
          x: step
          y: return

  repr-aux-eval:
    matrix:
      obs: ${representation.obs}
      objective: ${representation.auxiliary}
    cmd: >-
      mlddpg eval data/representation/runs/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux
      --out data/representation/eval/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux
      --rrd data/recordings/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux.rrd
    deps:
      - data/representation/runs/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux/policy.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/evaluate_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/evaluate.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/final.py
      - mlddpg/evaluate/fqe.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/fqe_run.py
      - mlddpg/evaluate/fqe_truth.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/recording.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/auxiliary.py
      - mlddpg/learn/ddpg.py
      - mlddpg/learn/engine.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - eval
    metrics:
      - data/representation/eval/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux/eval.json
    plots:
      - data/representation/eval/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux/fig4.png
      - data/representation/eval/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux/representation.png
      - data/recordings/arm2-${item.obs}-${representation.size}-ddpg-${item.objective}-aux.png

  repr-report:
    cmd: >-
      mlddpg report --runs data/runs,data/representation/runs --evals data/representation/eval
      --out data/representation/report
    deps:
      - data/runs
      - data/representation/runs
      - data/representation/eval
      - data/erd
      - data/models
      - data/fqe
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/report_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/report.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/common/threads.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/report/__init__.py
      - mlddpg/report/aggregate.py
      - mlddpg/report/comparisons_section.py
      - mlddpg/report/document.py
      - mlddpg/report/families.py
      - mlddpg/report/figures.py
      - mlddpg/report/fqe_section.py
      - mlddpg/report/learners_section.py
      - mlddpg/report/metrics.py
      - mlddpg/report/objectives_section.py
      - mlddpg/report/online_section.py
      - mlddpg/report/paper_numbers.py
      - mlddpg/report/policy_sections.py
      - mlddpg/report/stats.py
      - mlddpg/runs
    params:
      - arm2
      - octopus
      - gym
      - report.aggregate_samples
      - report.bootstrap_samples
      - report.families
      - report.final_steps
      - report.fqe
      - report.probe
      - report.probe_samples
      - report.references
      - report.seed
      - report.settle_eps
      - train.saturation_bound
    outs:
      - data/representation/report/report.md
    metrics:
      - data/representation/report/metrics.json
    plots:
      - data/representation/report/figures

  # The learners study (params study, docs/results/modern.md; `make modern`): every learner x
  # cell x obs on one ERD prefix of the arm, and on each entry of `tasks`. A cell's layer 1:
  # learned end to end (ddpg), a pre-trained one frozen (the grid's predictive model, or
  # repr-pretrain's for another objective: study.size in grid.size and representation.size), or
  # mode auxiliary. Every cell depends on its model file (the grid's for cells that use none).
  study-train:
    matrix:
      obs: ${study.obs}
      learner: ${study.learners}
      cell: ${study.cells}
    cmd: >-
      mlddpg train --algo ${item.cell.algo} --objective ${item.cell.objective}
      --layer1-mode ${item.cell.mode} --learner ${item.learner}
      --data data/erd/arm2-s${collect.seed}.npz --obs ${item.obs} --size ${study.size}
      --seeds ${grid.seeds} --model data/models/arm2-${item.obs}-${study.size}${item.cell.model}.pt
      --out data/study/runs/arm2-${item.obs}-${study.size}-${item.cell.name}-${item.learner}
    deps:
      - data/erd/arm2-s${collect.seed}.npz
      - data/models/arm2-${item.obs}-${study.size}${item.cell.model}.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - gym
      - grid.seeds
      - study.size
      - tasks
      - network
      - td3
      - td3bc
      - pretrain.ema
      - pretrain.lr
      - pretrain.reward_weight
      - pretrain.target_gradient
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.tau
      - train.threads
    outs:
      - data/study/runs/arm2-${item.obs}-${study.size}-${item.cell.name}-${item.learner}/policy.pt
      - data/study/runs/arm2-${item.obs}-${study.size}-${item.cell.name}-${item.learner}/checkpoint.pt
      - data/study/runs/arm2-${item.obs}-${study.size}-${item.cell.name}-${item.learner}/run.json
    plots:
      - data/study/runs/arm2-${item.obs}-${study.size}-${item.cell.name}-${item.learner}/curve.csv:
          x: step
          y: return

  study-bench:
    matrix:
      bench: ${tasks}
      obs: ${study.bench_obs}
      learner: ${study.learners}
      cell: ${study.bench_cells}
    cmd: >-
      mlddpg train --algo ${item.cell.algo} --objective ${item.cell.objective}
      --layer1-mode ${item.cell.mode} --learner ${item.learner}
      --data data/erd/${item.bench.name}-s${collect.seed}.npz --obs ${item.obs}
      --size ${item.bench.size} --seeds ${item.bench.seeds} --steps ${item.bench.steps}
      --model data/models/${item.bench.name}-${item.obs}-${item.bench.size}.pt
      --out data/study/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.cell.name}-${item.learner}
    deps:
      - data/erd/${item.bench.name}-s${collect.seed}.npz
      - data/models/${item.bench.name}-${item.obs}-${item.bench.size}.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - gym
      - grid.seeds
      - study.size
      - tasks
      - network
      - td3
      - td3bc
      - pretrain.ema
      - pretrain.lr
      - pretrain.reward_weight
      - pretrain.target_gradient
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.tau
      - train.threads
    outs:
      - data/study/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.cell.name}-${item.learner}/policy.pt
      - data/study/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.cell.name}-${item.learner}/checkpoint.pt
      - data/study/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.cell.name}-${item.learner}/run.json
    plots:
      - data/study/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.cell.name}-${item.learner}/curve.csv:
          x: step
          y: return

  study-report:
    cmd: >-
      mlddpg report --runs data/study/runs --evals data/study/eval --fqe data/study/fqe
      --out data/study/report
    deps:
      - data/study/runs
      - data/erd
      - data/models
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/report_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/report.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/common/threads.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/report/__init__.py
      - mlddpg/report/aggregate.py
      - mlddpg/report/comparisons_section.py
      - mlddpg/report/document.py
      - mlddpg/report/families.py
      - mlddpg/report/figures.py
      - mlddpg/report/fqe_section.py
      - mlddpg/report/learners_section.py
      - mlddpg/report/metrics.py
      - mlddpg/report/objectives_section.py
      - mlddpg/report/online_section.py
      - mlddpg/report/paper_numbers.py
      - mlddpg/report/policy_sections.py
      - mlddpg/report/stats.py
      - mlddpg/runs
    params:
      - arm2
      - octopus
      - gym
      - report.aggregate_samples
      - report.bootstrap_samples
      - report.families
      - report.final_steps
      - report.probe
      - report.probe_samples
      - report.references
      - report.seed
      - report.settle_eps
      - train.saturation_bound
    outs:
      - data/study/report/report.md
    metrics:
      - data/study/report/metrics.json
    plots:
      - data/study/report/figures

  # Controls of the reproduction (issue 7) on the arm, with the grid's seeds: ML-DDPG with a
  # random frozen layer 1, DDPG on the 6-dim state, and both algorithms at another tau.
  # controls.size is [] in the quick default (no stages).
  control-random:
    matrix:
      env: [arm2]
      obs: ${grid.obs}
      size: ${controls.size}
    cmd: >-
      mlddpg train --algo mlddpg-random --data data/erd/${item.env}-s${collect.seed}.npz
      --learner ddpg --layer1-mode frozen
      --obs ${item.obs} --size ${item.size} --seeds ${grid.seeds}
      --out data/controls/runs/${item.env}-${item.obs}-${item.size}-mlddpg-random
    deps:
      - data/erd/${item.env}-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - grid.seeds
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.tau
      - train.threads
    outs:
      - data/controls/runs/${item.env}-${item.obs}-${item.size}-mlddpg-random/policy.pt
      - data/controls/runs/${item.env}-${item.obs}-${item.size}-mlddpg-random/checkpoint.pt
      - data/controls/runs/${item.env}-${item.obs}-${item.size}-mlddpg-random/run.json
    plots:
      - data/controls/runs/${item.env}-${item.obs}-${item.size}-mlddpg-random/curve.csv:
          x: step
          y: return

  control-state:
    matrix:
      env: [arm2]
      size: ${controls.size}
    cmd: >-
      mlddpg train --algo ddpg --obs state --data data/erd/${item.env}-s${collect.seed}.npz
      --learner ddpg --layer1-mode frozen
      --size ${item.size} --seeds ${grid.seeds}
      --out data/controls/runs/${item.env}-state-${item.size}-ddpg
    deps:
      - data/erd/${item.env}-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - grid.seeds
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.tau
      - train.threads
    outs:
      - data/controls/runs/${item.env}-state-${item.size}-ddpg/policy.pt
      - data/controls/runs/${item.env}-state-${item.size}-ddpg/checkpoint.pt
      - data/controls/runs/${item.env}-state-${item.size}-ddpg/run.json
    plots:
      - data/controls/runs/${item.env}-state-${item.size}-ddpg/curve.csv:
          x: step
          y: return

  # ML-DDPG on the state: pre-trained, frozen layer 1 on the 6-dim state (why DDPG on the state
  # does not match ML-DDPG: the input or the frozen predictive layer).
  control-state-mlddpg:
    matrix:
      env: [arm2]
      size: ${controls.size}
    cmd: >-
      mlddpg pretrain --data data/erd/${item.env}-s${collect.seed}.npz --obs state
      --size ${item.size} --seeds ${grid.seeds} --out data/controls/models/${item.env}-state-${item.size}.pt &&
      mlddpg train --algo mlddpg --obs state --data data/erd/${item.env}-s${collect.seed}.npz
      --learner ddpg --layer1-mode frozen
      --size ${item.size} --seeds ${grid.seeds} --model data/controls/models/${item.env}-state-${item.size}.pt
      --out data/controls/runs/${item.env}-state-${item.size}-mlddpg
    deps:
      - data/erd/${item.env}-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/pretrain_command.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/pretrain.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - grid.seeds
      - network
      - pretrain.batch_size
      - pretrain.ema
      - pretrain.horizon
      - pretrain.log_interval
      - pretrain.lr
      - pretrain.objective
      - pretrain.reward_weight
      - pretrain.steps
      - pretrain.target_gradient
      - pretrain.threads
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.tau
      - train.threads
    outs:
      - data/controls/models/${item.env}-state-${item.size}.pt
      - data/controls/runs/${item.env}-state-${item.size}-mlddpg/policy.pt
      - data/controls/runs/${item.env}-state-${item.size}-mlddpg/checkpoint.pt
      - data/controls/runs/${item.env}-state-${item.size}-mlddpg/run.json
    plots:
      - data/controls/models/${item.env}-state-${item.size}.loss.csv:
          x: step
          y: loss
      - data/controls/runs/${item.env}-state-${item.size}-mlddpg/curve.csv:
          x: step
          y: return

  control-tau:
    matrix:
      env: [arm2]
      obs: ${grid.obs}
      size: ${controls.size}
      algo: ${grid.algo}
    cmd: >-
      mlddpg train --algo ${item.algo} --data data/erd/${item.env}-s${collect.seed}.npz
      --learner ddpg --layer1-mode frozen
      --obs ${item.obs} --size ${item.size} --seeds ${grid.seeds} --tau ${controls.tau}
      --model data/models/${item.env}-${item.obs}-${item.size}.pt
      --out data/controls/tau/${item.env}-${item.obs}-${item.size}-${item.algo}
    deps:
      - data/erd/${item.env}-s${collect.seed}.npz
      - data/models/${item.env}-${item.obs}-${item.size}.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - ${item.env}
      - grid.seeds
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.snapshot_interval
      - train.steps
      - train.threads
    outs:
      - data/controls/tau/${item.env}-${item.obs}-${item.size}-${item.algo}/policy.pt
      - data/controls/tau/${item.env}-${item.obs}-${item.size}-${item.algo}/checkpoint.pt
      - data/controls/tau/${item.env}-${item.obs}-${item.size}-${item.algo}/run.json
    plots:
      - data/controls/tau/${item.env}-${item.obs}-${item.size}-${item.algo}/curve.csv:
          x: step
          y: return

  control-report:
    matrix:
      size: ${controls.size}
    cmd: >-
      mlddpg report --runs data/runs,data/controls/runs --out data/controls/report-${item.size} &&
      mlddpg report --runs data/controls/tau --out data/controls/tau-report-${item.size}
    deps:
      - data/runs
      - data/eval
      - data/controls/runs
      - data/controls/tau
      - data/erd
      - data/models
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/report_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/report.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/common/threads.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/report/__init__.py
      - mlddpg/report/aggregate.py
      - mlddpg/report/comparisons_section.py
      - mlddpg/report/document.py
      - mlddpg/report/families.py
      - mlddpg/report/figures.py
      - mlddpg/report/fqe_section.py
      - mlddpg/report/learners_section.py
      - mlddpg/report/metrics.py
      - mlddpg/report/objectives_section.py
      - mlddpg/report/online_section.py
      - mlddpg/report/paper_numbers.py
      - mlddpg/report/policy_sections.py
      - mlddpg/report/stats.py
      - mlddpg/runs
    params:
      - arm2
      - octopus
      - report.aggregate_samples
      - report.bootstrap_samples
      - report.evals
      - report.families
      - report.final_steps
      - report.fqe
      - report.probe
      - report.probe_samples
      - report.references
      - report.seed
      - report.settle_eps
      - train.saturation_bound
    outs:
      - data/controls/report-${item.size}/report.md
      - data/controls/report-${item.size}/figures
      - data/controls/tau-report-${item.size}/report.md
      - data/controls/tau-report-${item.size}/figures
    metrics:
      - data/controls/report-${item.size}/metrics.json
      - data/controls/tau-report-${item.size}/metrics.json

  # The FQE study (params.yaml fqe_study, docs/fqe.md): DDPG and ML-DDPG runs on one ERD prefix
  # of the arm that keep a policy every fqe_study.snapshot_interval steps, then `mlddpg fqe` on
  # each run (its snapshots and final policy, on the run's own data, checked against the truth).
  fqe-ddpg:
    matrix:
      obs: ${fqe_study.obs}
    cmd: >-
      mlddpg train --algo ddpg --data data/erd/arm2-s${collect.seed}.npz --obs ${item.obs}
      --learner ddpg --layer1-mode frozen
      --size ${fqe_study.size} --seeds ${grid.seeds} --steps ${fqe_study.steps}
      --snapshot-interval ${fqe_study.snapshot_interval}
      --out data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-ddpg
    deps:
      - data/erd/arm2-s${collect.seed}.npz
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - fqe_study
      - grid.seeds
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.tau
      - train.threads
    outs:
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-ddpg/policy.pt
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-ddpg/checkpoint.pt
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-ddpg/run.json
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-ddpg/policies
    plots:
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-ddpg/curve.csv:
          x: step
          y: return

  fqe-mlddpg:
    matrix:
      obs: ${fqe_study.obs}
    cmd: >-
      mlddpg train --algo mlddpg --data data/erd/arm2-s${collect.seed}.npz --obs ${item.obs}
      --learner ddpg --layer1-mode frozen
      --size ${fqe_study.size} --seeds ${grid.seeds} --steps ${fqe_study.steps}
      --snapshot-interval ${fqe_study.snapshot_interval}
      --model data/models/arm2-${item.obs}-${fqe_study.size}.pt
      --out data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-mlddpg
    deps:
      - data/erd/arm2-s${collect.seed}.npz
      - data/models/arm2-${item.obs}-${fqe_study.size}.pt
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - fqe_study
      - grid.seeds
      - network
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.saturation_bound
      - train.saturation_weight
      - train.tau
      - train.threads
    outs:
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-mlddpg/policy.pt
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-mlddpg/checkpoint.pt
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-mlddpg/run.json
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-mlddpg/policies
    plots:
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-mlddpg/curve.csv:
          x: step
          y: return

  fqe:
    matrix:
      obs: ${fqe_study.obs}
      algo: [ddpg, mlddpg]
    cmd: >-
      mlddpg fqe data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-${item.algo}
      --out data/fqe/arm2-${item.obs}-${fqe_study.size}-${item.algo}
    deps:
      - data/erd/arm2-s${collect.seed}.npz
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-${item.algo}/policy.pt
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-${item.algo}/run.json
      - data/fqe/runs/arm2-${item.obs}-${fqe_study.size}-${item.algo}/policies
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/evaluate_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/evaluate.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/final.py
      - mlddpg/evaluate/fqe.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/fqe_run.py
      - mlddpg/evaluate/fqe_truth.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/recording.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/auxiliary.py
      - mlddpg/learn/ddpg.py
      - mlddpg/learn/engine.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - fqe
    metrics:
      - data/fqe/arm2-${item.obs}-${fqe_study.size}-${item.algo}/fqe.json

  # FQE of the extra tasks' runs (a Minari dataset that names no env has no other judge)
  fqe-bench:
    matrix:
      bench: ${tasks}
      obs: [unrelated, redundant]
      algo: [ddpg, mlddpg]
    cmd: >-
      mlddpg fqe data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}
      --out data/fqe/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}
    deps:
      - data/erd/${item.bench.name}-s${collect.seed}.npz
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}/policy.pt
      - data/runs/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}/run.json
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/evaluate_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/evaluate.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/final.py
      - mlddpg/evaluate/fqe.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/fqe_run.py
      - mlddpg/evaluate/fqe_truth.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/recording.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/auxiliary.py
      - mlddpg/learn/ddpg.py
      - mlddpg/learn/engine.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - gym
      - fqe
    metrics:
      - data/fqe/${item.bench.name}-${item.obs}-${item.bench.size}-${item.algo}/fqe.json

  # Learning while collecting (README "Learning online"): online_grid's runs x obs x algo, then
  # offline learning on each online run's final data, seed k on seed k's (`train --replay`).
  online:
    matrix:
      run: ${online_grid.runs}
      obs: ${online_grid.obs}
      algo: ${online_grid.algo}
    cmd: >-
      mlddpg train --online --env ${item.run.env} --obs ${item.obs} --algo ${item.algo}
      --learner ddpg --layer1-mode frozen
      --seeds ${item.run.seeds} --steps ${item.run.steps}
      --out data/online/runs/${item.run.name}-${item.obs}-${item.algo}
    deps:
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - octopus
      - gym
      - network
      - online
      - collect.out
      - collect.seed
      - collect.size
      - pretrain.batch_size
      - pretrain.ema
      - pretrain.horizon
      - pretrain.log_interval
      - pretrain.lr
      - pretrain.objective
      - pretrain.reward_weight
      - pretrain.steps
      - pretrain.target_gradient
      - pretrain.threads
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.data
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.model
      - train.saturation_bound
      - train.saturation_weight
      - train.size
      - train.snapshot_interval
      - train.tau
      - train.threads
    outs:
      - data/online/runs/${item.run.name}-${item.obs}-${item.algo}

  online-replay:
    matrix:
      run: ${online_grid.runs}
      obs: ${online_grid.obs}
      algo: ${online_grid.algo}
    cmd: >-
      mlddpg train --replay data/online/runs/${item.run.name}-${item.obs}-${item.algo}
      --learner ddpg --layer1-mode frozen
      --algo ${item.algo} --seeds ${item.run.seeds} --steps ${item.run.steps}
      --out data/online/replay/${item.run.name}-${item.obs}-${item.algo}
    deps:
      - data/online/runs/${item.run.name}-${item.obs}-${item.algo}
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/inputs.py
      - mlddpg/build/members_run.py
      - mlddpg/build/offline_run.py
      - mlddpg/build/online_run.py
      - mlddpg/build/requests.py
      - mlddpg/build/train_command.py
      - mlddpg/build/training.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/progress.py
      - mlddpg/cli/train.py
      - mlddpg/common
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/members.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/collect.py
      - mlddpg/data/erd.py
      - mlddpg/data/online_data.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/during_training.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn
      - mlddpg/pipeline/__init__.py
      - mlddpg/pipeline/import_graph.py
      - mlddpg/runs/__init__.py
      - mlddpg/runs/curve.py
      - mlddpg/runs/layout.py
      - mlddpg/runs/spec.py
    params:
      - arm2
      - octopus
      - gym
      - network
      - online
      - pretrain.batch_size
      - pretrain.ema
      - pretrain.horizon
      - pretrain.log_interval
      - pretrain.lr
      - pretrain.objective
      - pretrain.reward_weight
      - pretrain.steps
      - pretrain.target_gradient
      - pretrain.threads
      - train.actor_lr
      - train.aux_weight
      - train.batch_size
      - train.checkpoint_interval
      - train.critic_l2
      - train.critic_lr
      - train.data
      - train.engine
      - train.eval_interval
      - train.eval_workers
      - train.gamma
      - train.model
      - train.obs
      - train.saturation_bound
      - train.saturation_weight
      - train.size
      - train.snapshot_interval
      - train.tau
      - train.threads
    outs:
      - data/online/replay/${item.run.name}-${item.obs}-${item.algo}/policy.pt
      - data/online/replay/${item.run.name}-${item.obs}-${item.algo}/checkpoint.pt
      - data/online/replay/${item.run.name}-${item.obs}-${item.algo}/run.json
    plots:
      - data/online/replay/${item.run.name}-${item.obs}-${item.algo}/curve.csv:
          x: step
          y: return

  report:
    cmd: mlddpg report --runs data/runs,data/online/runs,data/online/replay --out data/report
    deps:
      - data/runs
      - data/online/runs
      - data/online/replay
      - data/eval
      - data/erd
      - data/models
      - data/fqe
      - mlddpg/__init__.py
      - mlddpg/build/__init__.py
      - mlddpg/build/command_params.py
      - mlddpg/build/report_command.py
      - mlddpg/build/requests.py
      - mlddpg/cli/__init__.py
      - mlddpg/cli/app.py
      - mlddpg/cli/help.py
      - mlddpg/cli/report.py
      - mlddpg/common/__init__.py
      - mlddpg/common/atomic.py
      - mlddpg/common/errors.py
      - mlddpg/common/interrupts.py
      - mlddpg/common/noise.py
      - mlddpg/common/schema.py
      - mlddpg/common/seeding.py
      - mlddpg/common/threads.py
      - mlddpg/config/__init__.py
      - mlddpg/config/algorithms.py
      - mlddpg/config/grids.py
      - mlddpg/config/learners.py
      - mlddpg/config/member_keys.py
      - mlddpg/config/observation_types.py
      - mlddpg/config/params.py
      - mlddpg/config/plant_constants.py
      - mlddpg/config/plants.py
      - mlddpg/config/tuning.py
      - mlddpg/data/__init__.py
      - mlddpg/data/erd.py
      - mlddpg/data/replay.py
      - mlddpg/envs
      - mlddpg/evaluate/__init__.py
      - mlddpg/evaluate/figures.py
      - mlddpg/evaluate/fqe_format.py
      - mlddpg/evaluate/probe.py
      - mlddpg/evaluate/rollout.py
      - mlddpg/learn/__init__.py
      - mlddpg/learn/member_values.py
      - mlddpg/learn/nets.py
      - mlddpg/learn/objectives.py
      - mlddpg/learn/optim.py
      - mlddpg/learn/policy_file.py
      - mlddpg/learn/pretrain.py
      - mlddpg/report/__init__.py
      - mlddpg/report/aggregate.py
      - mlddpg/report/comparisons_section.py
      - mlddpg/report/document.py
      - mlddpg/report/families.py
      - mlddpg/report/figures.py
      - mlddpg/report/fqe_section.py
      - mlddpg/report/learners_section.py
      - mlddpg/report/metrics.py
      - mlddpg/report/objectives_section.py
      - mlddpg/report/online_section.py
      - mlddpg/report/paper_numbers.py
      - mlddpg/report/policy_sections.py
      - mlddpg/report/stats.py
      - mlddpg/runs
    params:
      - arm2
      - octopus
      - gym
      - report.aggregate_samples
      - report.bootstrap_samples
      - report.evals
      - report.families
      - report.final_steps
      - report.fqe
      - report.probe
      - report.probe_samples
      - report.references
      - report.seed
      - report.settle_eps
      - train.saturation_bound
    outs:
      - data/report/report.md
    metrics:
      - data/report/metrics.json
    plots:
      - data/report/figures
