grid:
  obs:
  - unrelated
  - redundant
  size:
  - 30000
  algo:
  - ddpg
  - mlddpg
  seeds: 0-4
controls:
  size: []
  tau: 0.01
representation:
  objectives:
  - reconstruction
  - inverse
  - reward
  - next-observation
  - self-predictive
  - sale
  - multistep
  auxiliary:
  - predictive
  - self-predictive
  obs:
  - unrelated
  - redundant
  size: 30000
octopus_grid:
  obs:
  - unrelated
  - redundant
  size:
  - 3000
  algo:
  - ddpg
  - mlddpg
  seeds: 0-1
  steps: 1000
  collect_size: 3000
benchmarks: []
gym:
  noise_per_dim: 2
  frames: 4
  action_frames: 3
  ou:
    theta: 0.6
    std_fraction: 0.2
  eval_episodes: 5
  eval_seed: 20160912
  max_episode_steps: 0
arm2:
  link_length:
  - 1.0
  - 1.0
  link_mass:
  - 0.5
  - 0.5
  gear:
  - 24.5
  - 12.25
  damping:
  - 1.0
  - 0.5
  gravity: 9.81
  control_dt: 0.02
  physics_dt: 0.002
  episode_seconds: 20.0
  reference_period: 3.0
  reference_angle_range: 0.5
  eval_reference_seed: 20160912
  initial_angle_range: 0.0
  velocity_weight: 0.05
  n_noise: 12
  angle_frames: 6
  action_frames: 5
  ou:
    theta: 0.6
    std_fraction: 0.2
octopus:
  food:
  - 10.0
  - -1.0
  episode_actions: 100
  eval_actions: 50
  random_actions: 20
  control_dt: 0.1
  n_noise: 96
  frames: 4
  action_frames: 3
  ou:
    theta: 0.05
    std_fraction: 0.2
    start: stationary
collect:
  env: arm2
  size: 90000
  seed: 0
  out: data/erd/{env}-s{seed}.npz
network:
  hidden: 100
  batch_norm: true
  bn_momentum: 0.01
  bn_init: unit
  bn_placement: input
  critic_action: layer2
  actor_output: linear
pretrain:
  data: data/erd/arm2-s0.npz
  obs: unrelated
  size: 30000
  seeds: 0-4
  out: data/models/{env}-{obs}-{size}{objective}.pt
  steps: 5000
  batch_size: 64
  lr: 0.001
  reward_weight: 10.0
  target_gradient: false
  objective: predictive
  ema: 0.01
  horizon: 5
  log_interval: 100
  threads: 1
train:
  algo: mlddpg
  data: data/erd/arm2-s0.npz
  obs: unrelated
  size: 30000
  seeds: 0-4
  model: data/models/{env}-{obs}-{size}{objective}.pt
  out: data/runs/{env}-{obs}-{size}-{algo}{objective}{learner}{mode}
  steps: 40000
  batch_size: 64
  actor_lr: 0.0001
  critic_lr: 0.001
  gamma: 0.99
  tau: 0.001
  critic_l2: 0.002
  saturation_weight: 50.0
  saturation_bound: 5.0
  eval_interval: 100
  checkpoint_interval: 5000
  threads: 0
  engine: auto
  eval_workers: 1
  learner: ddpg
  snapshot_interval: 0
  layer1_mode: frozen
  aux_weight: 1.0
td3:
  target_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
td3bc:
  alpha: 2.5
fqe:
  steps: 2000
  lr: 0.001
  batch: 64
  target_update: 100
  hidden: 100
  truth_episodes: 5
  bootstrap_samples: 2000
  seed: 0
  threads: 1
fqe_study:
  obs:
  - unrelated
  size: 30000
  steps: 2000
  snapshot_interval: 500
online:
  warmup: 1000
  noise_fraction: 0.0
  model_steps: 1
  model_sync: 1000
online_grid:
  obs:
  - unrelated
  algo:
  - ddpg
  - mlddpg
  runs:
  - name: arm2
    env: arm2
    seeds: 0-1
    steps: 2000
eval:
  record: true
  threads: 1
report:
  runs: data/runs
  evals: data/eval
  fqe: data/fqe
  out: data/report
  final_steps: 1000
  settle_eps: 0.05
  bootstrap_samples: 10000
  seed: 0
  probe: true
  probe_samples: 4000
