# mlddpg parameters. [paper] = stated in the paper, [ours] = our choice (docs/plants.md),
# [quick] = the quick default of `dvc repro` / `make repro` (minutes on 2 cores); the paper's
# protocol overrides exactly these (`make paper`; `make paper-set` prints its -S values).
grid:                          # the 2-link arm's grid in dvc.yaml (seeds batched inside a stage)
  obs: [unrelated, redundant]
  size: [15000, 30000]         # [quick] paper: [15000, 30000, 90000] (prefixes of one ERD)
  algo: [ddpg, mlddpg]
  seeds: "0-2"                 # [quick] paper: 0-4

controls:                      # the reproduction's controls on the arm (dvc.yaml control-*)
  size: []                     # [quick] none; paper protocol: [30000]
  tau: 0.01                    # the sensitivity run's tau, both algorithms

representation:                # the representation study (dvc.yaml repr-*): layer-1 objectives
  objectives: [reconstruction] # [quick] paper protocol: [reconstruction, inverse, reward, next-observation,
                               #   self-predictive, sale, multistep]
  auxiliary: [predictive]      # [quick] paper protocol: [predictive, self-predictive]; DDPG with
                               # --layer1-mode auxiliary on each (dvc.yaml repr-aux)
  obs: [unrelated]             # [quick] paper protocol: [unrelated, redundant]
  size: 30000                  # one ERD prefix (in grid.size: DDPG and ML-DDPG come from the grid)

study:                         # the learners study (dvc.yaml study-*, docs/results/modern.md; `make modern`):
                               # every learner x cell x obs on one ERD prefix of the arm, each cell paired
                               # seed by seed with the paper's ML-DDPG (ddpg, predictive) and with the
                               # same learner's end-to-end cell
  learners: [ddpg, td3bc]      # ddpg | td3 | td3bc (train.learner)
  obs: [unrelated]             # [quick] make modern: [unrelated, redundant]
  size: 30000                  # in grid.size (the predictive layer) and representation.size (the others)
  cells:                       # where layer 1 comes from; model: the pre-trained file's suffix
    - {name: end-to-end, algo: ddpg, objective: predictive, mode: frozen, model: ""}
    - {name: predictive, algo: mlddpg, objective: predictive, mode: frozen, model: ""}
    - {name: reconstruction, algo: mlddpg, objective: reconstruction, mode: frozen, model: "-reconstruction"}
                               # [quick] make modern: reward (in representation.objectives)
    - {name: predictive-aux, algo: ddpg, objective: predictive, mode: auxiliary, model: ""}
  bench_obs: [unrelated]       # the same on every entry of `tasks` (its predictive layer)
  bench_cells:
    - {name: end-to-end, algo: ddpg, objective: predictive, mode: frozen, model: ""}
    - {name: predictive, algo: mlddpg, objective: predictive, mode: frozen, model: ""}
    - {name: predictive-aux, algo: ddpg, objective: predictive, mode: auxiliary, model: ""}

octopus_grid:                  # the octopus's grid (the paper's Sec. IV: one ERD size)
  obs: [unrelated, redundant]
  size: [3000]                 # [quick] paper: [90000] (prefix of the collected ERD)
  algo: [ddpg, mlddpg]
  seeds: "0-1"                 # [quick] paper: 0-2
  steps: 1000                  # [quick] paper: 30000 learning steps
  collect_size: 3000           # [quick] paper: 90000 (about 2 minutes here)

tasks:                         # extra tasks (any Gymnasium id) through the same stages (README "Your own task")
  - name: pendulum             # file-safe name of its outputs (data/runs/pendulum-...)
    env: Pendulum-v1           # a Gymnasium id with Box actions, or minari:DATASET_ID
    size: 3000                 # [quick] ERD size (collected; a Minari import keeps all)
    seeds: "0-1"               # [quick]
    steps: 1000                # [quick] learning steps

gym:                           # every Gymnasium env (mlddpg/config/plant_constants.py GymConfig)
  noise_per_dim: 2             # o_unrelated: 2 noise inputs per observation dimension (the arm's 12:6)
  frames: 4                    # o_redundant: the last 4 observations ...
  action_frames: 3             # ... and the last 3 actions, zero-padded at an episode's start
  ou:                          # exploration: OU as on the arm, around the action range's centre,
    theta: 0.6
    std_fraction: 0.2          # stationary std 1/5 of the half range (limit at 5 std, Sec. III-D)
  eval_episodes: 5             # each evaluation: 5 episodes per seed, mean undiscounted return
  eval_seed: 20160912          # episode e resets with eval_seed + e
  max_episode_steps: 0         # 0: the env's own time limit

arm2:                          # 2-link arm, docs/plants.md#the-2-link-arm; [found] = de Bruin's
                               # tddebruin/dlforce-memexp-torch, deeprl-torch/lib/sb_test.lua
  link_length: [1.0, 1.0]      # [ours] m
  link_mass: [0.5, 0.5]        # [ours] kg
  gear: [24.5, 12.25]          # [ours] N m per unit input, u in [-1, 1]: the limit at 5 std of
                               # the exploration with its torque std as before (4.9 / 2.45 N m;
                               # was 15 / 7.5 at 3 std), set after a 3-seed learning check
                               # (docs/results/fidelity.md)
  damping: [1.0, 0.5]          # [ours] N m s (back-EMF and friction)
  gravity: 9.81                # [paper/inferred] vertical plane
  control_dt: 0.02             # [found] 50 Hz (sb_test.lua SAMPLE_RATE)
  physics_dt: 0.002            # [ours] 10 sub-steps, implicitfast
  episode_seconds: 20.0        # [found] 1000 control steps (sb_test.lua EPISODE_LENGTH)
  reference_period: 3.0        # [found] training reference redrawn every 3 s (sb_test.lua
                               # REF_REFRESH_INTERVAL; its test as written fires every 1 s)
  reference_angle_range: 0.5   # [found] reference pose U[-0.5, 0.5] rad per joint (sb_test.lua)
  eval_reference_seed: 20160912  # [ours] the fixed evaluation reference sequence
  initial_angle_range: 0.0     # [ours] data episodes start at rest at theta = 0
  velocity_weight: 0.05        # [ours] w in r = -(D + w ||thetadot||)
  n_noise: 12                  # [paper] white-noise inputs of o_unrelated
  angle_frames: 6              # [paper] theta_t .. theta_{t-5} in o_redundant
  action_frames: 5             # [paper] a_{t-1} .. a_{t-5} in o_redundant
  ou:                          # [ours] exploration: x <- x - theta x + sigma N(0, 1) per control step
    theta: 0.6                 # [found] value (sb_test.lua's OU, there updated at 1 kHz)
    std_fraction: 0.2          # [inferred] our reading of Sec. III-D: the limit at 5 std (std 0.2; was 0.33)

octopus:                       # octopus arm, docs/plants.md#the-octopus-arm ([found] constants: envs/octopus.py,
                               # from btanner/rl-competition 2008/private/environments/OctopusArm/src/Octopus/
                               # and mrugacz95/octopus-arm-rl tests_hard/test_0.000.xml)
  food: [10.0, -1.0]           # [ours] fixed per run, not in the state (the paper: randomly
                               # placed; its Table I state has no room for the food's position)
  episode_actions: 100         # [ours] data episodes (end earlier on touch)
  eval_actions: 50             # [ours] from the straight arm at rest (the paper describes the arm's evaluation only)
  random_actions: 20           # generalisation test: [paper] 2 s of random excitation first, [ours] 20 actions
  control_dt: 0.1              # [ours] seconds per action, chosen so that the paper's 1.5 s is 15 actions
  n_noise: 96                  # [paper] white-noise inputs of o_unrelated (192 = 96 + 96)
  frames: 4                    # [ours] o_redundant: 4 frames of 50 ...
  action_frames: 3             # [ours] ... plus the 3 last actions: 4 x 50 + 3 x 36 = 308
  ou:                          # [ours] OU around 0.5 on each activation, clipped to [0, 1]
    theta: 0.05
    std_fraction: 0.2          # [inferred] Sec. III-D: std 0.1, [0, 1] at 5 std (was sigma 0.15,
                               # std 0.48 before the clip: the range at ~1 std)
    start: stationary          # [ours] each episode's OU drawn from its stationary distribution
                               # (from the centre, the 90K data's std was ~5% below 0.1)

collect:
  env: arm2
  size: 30000                  # [quick] paper: 90000, the largest ERD; 15K and 30K are prefixes
  seed: 0
  out: "data/erd/{env}-s{seed}.npz"

network:                       # docs/method.md
  hidden: 100                  # [paper] units in every hidden layer
  batch_norm: true             # [ours] placement: on the observation input, part of layer 1
  bn_momentum: 0.01            # [ours]
  bn_init: unit                # [ours] running statistics start at (0, 1); data: at the ERD's
                               # input mean and variance (docs/results/fidelity.md)
  bn_placement: input          # [ours] input | every-layer | fixed (docs/method.md#network-shapes-and-batch-normalisation)
  critic_action: layer2        # [ours] where the action enters the critic: layer2 | input
  actor_output: linear         # [ours] linear (held by the saturation penalty) | tanh
  bn_affine: true              # [ours] batch norm's scale and shift learned (false: 1 and 0)
  bn_actor_loss: batch         # [ours] the critic's statistics in the actor's loss: batch | running
  bn_target: running           # [ours] the target networks' statistics: running | batch

pretrain:                      # model network, loss L_m (docs/method.md)
  data: data/erd/arm2-s0.npz
  obs: unrelated
  size: 30000
  seeds: "0-4"
  out: "data/models/{env}-{obs}-{size}{objective}.pt"   # {objective}: "" for predictive
  steps: 1000                  # [quick] paper protocol: 5000 [ours] M
  batch_size: 64               # [ours]
  lr: 0.001                    # [paper] alpha_m
  reward_weight: 10.0          # [paper] lambda_m
  target_gradient: false       # [ours] stop-gradient on the target s_{t+1}
  objective: predictive        # the paper's L_m; reconstruction | inverse | reward | next-observation | self-predictive | sale | multistep
  ema: 0.01                    # [ours] self-predictive: the rate of the EMA copy of layer 1 it predicts
  horizon: 5                   # [ours] multistep: steps of the latent rollout
  log_interval: 100
  threads: 1

train:                         # DDPG / ML-DDPG (the paper's method and Sec. IV; docs/method.md)
  algo: mlddpg
  data: data/erd/arm2-s0.npz
  obs: unrelated
  size: 30000
  seeds: "0-4"
  model: "data/models/{env}-{obs}-{size}{objective}.pt"
  out: "data/runs/{env}-{obs}-{size}-{algo}{objective}{learner}{mode}"   # {learner}: "" for ddpg, {mode}: "" for frozen
  steps: 3000                  # [quick] paper: 40000
  batch_size: 64               # [ours]
  actor_lr: 0.0001             # [paper]
  critic_lr: 0.001             # [paper]
  gamma: 0.99                  # [paper]
  tau: 0.01                    # [quick] paper: 0.001 (too slow for 3000 steps)
  critic_l2: 0.002             # [paper]
  saturation_weight: 50.0      # [paper] lambda_a
  saturation_bound: 5.0        # [paper]
  eval_interval: 100           # [paper]
  checkpoint_interval: 5000
  threads: 0                   # 0: the engine's rule, 1 thread (2 are opt-in: benchmarks.speed busy, common/threads.py)
  engine: auto                 # auto: compiled from 10,000 learning steps on; eager | compiled
  eval_workers: 0              # 1: a second process on the other core shares the evaluations
                               # with the trainer (bit-identical curves; `make paper` uses it)
  learner: ddpg                # [paper] ddpg | td3 | td3bc: how actor and critic learn, under
                               # any layer 1 (--algo); docs/method.md#learners
  snapshot_interval: 0         # > 0: OUT/policies/step-<n>.pt every n steps (for `mlddpg fqe`)
  layer1_mode: frozen          # [paper] frozen | auxiliary: layer 1 keeps learning with the
                               # objective's loss beside the critic's (docs/objectives.md)
  aux_weight: 1.0              # [ours] auxiliary: the weight of the objective's loss

td3:                           # TD3 (Fujimoto et al. 2018), `--learner td3` and td3bc; scaled action units
  target_noise: 0.2            # [found] target policy smoothing: sigma ...
  noise_clip: 0.5              # [found] ... clipped to +-0.5
  policy_delay: 2              # [found] critic updates per actor (and target) update

td3bc:                         # TD3+BC (Fujimoto & Gu 2021), `--learner td3bc`
  alpha: 2.5                   # [found] lambda = alpha / mean |Q|

fqe:                           # fitted Q evaluation, `mlddpg fqe RUN` (docs/fqe.md); gamma: the run's
  steps: 20000                 # [ours] regression steps, the quick default too (2,000 had not
                               # converged on the quick ERDs; docs/fqe.md "Convergence")
  lr: 0.001                    # [ours] Adam
  batch: 64                    # [ours] transitions per member per step
  target_update: 100           # [ours] steps between copies of Q into Q' (1000: too few backups
                               # for gamma 0.99 in 20,000 steps, docs/results/fqe.md)
  hidden: 100                  # [ours] Q's hidden units (the paper's critic width)
  truth_episodes: 5            # [quick] docs/results/fqe.md: 20 rollouts per policy and seed (0: no check)
  bootstrap_samples: 2000
  seed: 0                      # of the bootstrap streams
  threads: 1

fqe_study:                     # the FQE study (dvc.yaml fqe-*): DDPG and ML-DDPG runs that keep a
  obs: [unrelated]             # policy every snapshot_interval steps, then `mlddpg fqe` on each
                               # [quick] docs/results/fqe.md: [unrelated, redundant]
  size: 30000                  # in grid.size (ML-DDPG's layer 1 is the grid's model)
  steps: 2000                  # [quick] docs/results/fqe.md: 40000
  snapshot_interval: 500       # [quick] docs/results/fqe.md: 4000

online:                        # `mlddpg train --online` (README "Learning online")
  warmup: 1000                 # [ours] OU exploration steps per seed before learning (no --data)
  noise_fraction: 0.0          # [ours] exploration std / half the action range; 0: the plant's ou.std_fraction
  model_steps: 1               # [ours] model-loss updates per learning step (ML-DDPG)
  model_sync: 1000             # [ours] learning steps between copies of the model's layer 1

online_grid:                   # the pipeline's online runs (dvc.yaml online-*): `mlddpg train --online`
                               # per run x obs x algo, then offline learning on each seed's
                               # collected data (`--replay`); the report pairs them by seed
  obs: [unrelated]             # [quick] docs/results: [unrelated, redundant]
  algo: [ddpg, mlddpg]
  runs:
    - name: arm2               # file-safe name of its outputs (data/online/runs/arm2-...)
      env: arm2                # a registered plant (arm2, octopus) or a Gymnasium id
      seeds: "0-1"             # [quick] docs/results: 0-4
      steps: 2000              # [quick] docs/results: 40000 (with train.tau 0.001)

eval:                          # `mlddpg eval RUN_DIR`
  record: true                 # write the Rerun .rrd and its PNG (dvc.yaml declares the PNG: keep true there)
  threads: 1

report:                        # `mlddpg report`
  runs: data/runs
  evals: data/eval             # final-policy evaluations (optional)
  fqe: data/fqe                # fitted Q evaluations, data/fqe/<run>/fqe.json (optional)
  out: data/report
  final_steps: 1000            # [paper] c
  settle_eps: 0.05             # [paper] epsilon
  bootstrap_samples: 10000
  seed: 0
  probe: true
  probe_samples: 4000
  families: []                 # [ours] Holm families, [{name, settings: [env/obs/size globs]}]; []: one of every setting
  references:                  # [ours] the reward's upper bound per env (the aggregate's score 1)
    - {env: arm2, high: 0.0}
  aggregate_samples: 2000      # the rliable aggregate's stratified bootstrap

tune:                          # `mlddpg tune` (docs/tuning.md): the budget, the same for every algorithm compared
  trials: 48                   # [ours] trials in all
  rounds: 4                    # [ours] round r asks trials / rounds
  seeds_per_trial: 1           # [ours]
  first_seed: 1000             # [ours] trial n's seeds start at first_seed + n * seeds_per_trial
  sampler_seed: 0              # [ours] trial n is asked by TPE seeded sampler_seed + n
  select: rollout              # rollout (the validation reference) | fqe (fitted Q evaluation, the ERD alone)
  space:                       # dotted params key -> {low, high[, log]} or {choices: [...]}
    train.actor_lr: {low: 1.0e-5, high: 1.0e-3, log: true}
    train.critic_lr: {low: 1.0e-4, high: 1.0e-2, log: true}
    train.tau: {low: 0.0005, high: 0.01, log: true}
    network.bn_placement: {choices: [input, every-layer, fixed]}
  out: "data/tune/{env}-{obs}-{size}-{algo}{learner}"
