# mlddpg parameters. [paper] = stated in the paper, [ours] = our choice (see BENCHMARKS.md).
arm2:                          # 2-link arm, BENCHMARKS.md section 1
  link_length: [1.0, 1.0]      # [ours] m
  link_mass: [0.5, 0.5]        # [ours] kg
  gear: [15.0, 7.5]            # [ours] N m per unit input, u in [-1, 1]
  damping: [1.0, 0.5]          # [ours] N m s (back-EMF and friction)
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

collect:
  env: arm2
  size: 90000                  # [paper] the largest ERD; 15K and 30K are its prefixes
  seed: 0
  out: data/erd/arm2-s0.npz

network:                       # PAPER.md section 3
  hidden: 100                  # [paper] units in every hidden layer
  batch_norm: true             # [ours] placement: on the observation input, part of layer 1
  bn_momentum: 0.01            # [ours]

pretrain:                      # model network, loss L_m (PAPER.md section 3)
  data: data/erd/arm2-s0.npz
  obs: unrelated
  size: 30000
  seeds: "0-4"
  out: "data/models/{env}-{obs}-{size}.pt"
  steps: 5000                  # [ours] M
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
  seeds: "0-4"
  model: "data/models/{env}-{obs}-{size}.pt"
  out: "data/runs/{env}-{obs}-{size}-{algo}"
  steps: 40000                 # [paper]
  batch_size: 64               # [ours]
  actor_lr: 0.0001             # [paper]
  critic_lr: 0.001             # [paper]
  gamma: 0.99                  # [paper]
  tau: 0.001                   # [paper]
  critic_l2: 0.002             # [paper]
  saturation_weight: 50.0      # [paper] lambda_a
  saturation_bound: 5.0        # [paper]
  eval_interval: 100           # [paper]
  checkpoint_interval: 5000
  threads: 1
