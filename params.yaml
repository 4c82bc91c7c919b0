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
