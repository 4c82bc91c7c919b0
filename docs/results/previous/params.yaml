# mlddpg parameters. [paper] = stated in the paper, [ours] = our choice (see BENCHMARKS.md),
# [quick] = the quick default of `dvc repro` / `make repro` (minutes on 2 cores); the paper's
# protocol overrides exactly these (README: `make paper`, or params/paper.yaml's values).
grid:                          # the 2-link arm's grid in dvc.yaml (seeds batched inside a stage)
  obs:
  - unrelated
  - redundant
  size:                        # [quick] paper: [15000, 30000, 90000] (prefixes of one ERD)
  - 15000
  - 30000
  - 90000
  algo:
  - ddpg
  - mlddpg
  seeds: 0-4                   # [quick] paper: 0-4

controls:                      # the reproduction's controls on the arm (dvc.yaml control-*)
  size:                        # [quick] none; paper protocol: [30000]
  - 30000
  tau: 0.01                    # the sensitivity run's tau, both algorithms

octopus_grid:                  # the octopus's grid (PAPER.md section 7: one ERD size)
  obs:
  - unrelated
  - redundant
  size:                        # [quick] paper: [90000] (prefix of the collected ERD)
  - 90000
  algo:
  - ddpg
  - mlddpg
  seeds: 0-2                   # [quick] paper: 0-2
  steps: 30000                 # [quick] paper: 30000 learning steps
  collect_size: 90000          # [quick] paper: 90000 (about 2 minutes here)

arm2:                          # 2-link arm, BENCHMARKS.md section 1
  link_length:                 # [ours] m
  - 1.0
  - 1.0
  link_mass:                   # [ours] kg
  - 0.5
  - 0.5
  gear:                        # [ours] N m per unit input, u in [-1, 1]
  - 15.0
  - 7.5
  damping:                     # [ours] N m s (back-EMF and friction)
  - 1.0
  - 0.5
  gravity: 9.81                # [paper/inferred] vertical plane
  control_dt: 0.02             # [found] 50 Hz
  physics_dt: 0.002            # [ours] 10 sub-steps, implicitfast
  episode_seconds: 20.0        # [found] 1000 control steps
  reference_period: 3.0        # [found] training reference redrawn every 3 s
  reference_angle_range: 0.5   # [found] reference pose U[-0.5, 0.5] rad per joint
  eval_reference_seed: 20160912  # [ours] the fixed evaluation reference sequence
  initial_angle_range: 0.0     # [ours] data episodes start at rest at theta = 0
  velocity_weight: 0.05        # [ours] w in r = -(D + w ||thetadot||)
  n_noise: 12                  # [paper] white-noise inputs of o_unrelated
  angle_frames: 6              # [paper] theta_t .. theta_{t-5} in o_redundant
  action_frames: 5             # [paper] a_{t-1} .. a_{t-5} in o_redundant
  ou:                          # [found/ours] exploration: x <- x - theta x + sigma N(0, 1)
    theta: 0.6
    sigma: 0.3
    mu: 0.0

octopus:                       # octopus arm, BENCHMARKS.md section 2 (found constants: envs/octopus.py)
  food:                        # [ours] fixed per run, not in the state
  - 10.0
  - -1.0
  episode_actions: 100         # [ours] data episodes (end earlier on touch)
  eval_actions: 50             # [paper/ours] from the straight arm at rest
  random_actions: 20           # [paper] generalisation test: 2 s of random excitation first
  control_dt: 0.1              # [inferred] seconds per action
  n_noise: 96                  # [paper] white-noise inputs of o_unrelated (192 = 96 + 96)
  frames: 4                    # [ours] o_redundant: 4 frames of 50 ...
  action_frames: 3             # [ours] ... plus the 3 last actions: 4 x 50 + 3 x 36 = 308
  ou:                          # [ours] OU around 0.5 on each activation, clipped to [0, 1]
    theta: 0.05
    sigma: 0.15
    mu: 0.5

collect:
  env: arm2
  size: 90000                  # [quick] paper: 90000, the largest ERD; 15K and 30K are prefixes
  seed: 0
  out: data/erd/{env}-s{seed}.npz

network:                       # PAPER.md section 3
  hidden: 100                  # [paper] units in every hidden layer
  batch_norm: true             # [ours] placement: on the observation input, part of layer 1
  bn_momentum: 0.01            # [ours]

pretrain:                      # model network, loss L_m (PAPER.md section 3)
  data: data/erd/arm2-s0.npz
  obs: unrelated
  size: 30000
  seeds: 0-4
  out: data/models/{env}-{obs}-{size}.pt
  steps: 5000                  # [quick] paper protocol: 5000 [ours] M
  batch_size: 64               # [ours]
  lr: 0.001                    # [paper] alpha_m
  reward_weight: 10.0          # [paper] lambda_m
  target_gradient: false       # [ours] stop-gradient on the target s_{t+1}
  log_interval: 100
  threads: 1

train:                         # DDPG / ML-DDPG (PAPER.md sections 2-4)
  algo: mlddpg
  data: data/erd/arm2-s0.npz
  obs: unrelated
  size: 30000
  seeds: 0-4
  model: data/models/{env}-{obs}-{size}.pt
  out: data/runs/{env}-{obs}-{size}-{algo}
  steps: 40000                 # [quick] paper: 40000
  batch_size: 64               # [ours]
  actor_lr: 0.0001             # [paper]
  critic_lr: 0.001             # [paper]
  gamma: 0.99                  # [paper]
  tau: 0.001                   # [quick] paper: 0.001 (too slow for 3000 steps)
  critic_l2: 0.002             # [paper]
  saturation_weight: 50.0      # [paper] lambda_a
  saturation_bound: 5.0        # [paper]
  eval_interval: 100           # [paper]
  checkpoint_interval: 5000
  threads: 1
  engine: compiled             # autograd | fused (hand-written gradients) | compiled (fused,
                               # torch.compile'd: ~20 s to compile, pays off past ~10K steps)
  eval_workers: 1              # 1: a second process on the other core shares the evaluations
                               # with the trainer (bit-identical curves; `make paper` uses it)

eval:                          # `mlddpg eval RUN_DIR`
  record: true                 # write the Rerun .rrd (dvc.yaml declares it: keep true there)
  threads: 1

report:                        # `mlddpg report`
  runs: data/runs
  evals: data/eval             # final-policy evaluations (optional)
  out: data/report
  final_steps: 1000            # [paper] c
  settle_eps: 0.05             # [paper] epsilon
  bootstrap_samples: 10000
  seed: 0
  probe: true
  probe_samples: 4000
