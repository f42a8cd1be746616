# Bad input: a table's rows filtered to an algorithm its group does not run.
# expect: tables.bad_reward.algorithms | `td3` is not an algorithm of the table's group, so it would show no row
experiment: bad
defaults:
  steps: 100
  learning_starts: 50
  buffer_size: 1000
  eval_every: 50
  eval_episodes: 2
  record_episodes: 1
  device: cpu
  sac:
    hidden: [8, 8]
    batch_size: 16
    actor_lr: 3.0e-4
    critic_lr: 3.0e-4
    alpha_lr: 3.0e-4
    gamma: 0.99
    tau: 0.005
  td3:
    hidden: [8, 8]
    batch_size: 16
    policy_delay: 2
    policy_noise: 0.2
    noise_clip: 0.5
  d4pg:
    hidden: [8, 8]
    batch_size: 16
    n_step: 5
    atoms: 51
    v_min: -150.0
    v_max: 150.0
    target_update_period: 100
  caps:
    lambda_t: 1.0
    sigma: 0.05
  grad_caps:
    lambda_t: 1.0
    epsilon: 1.0e-6
  tasks:
    wave:
      amplitude: 1.0
      period: 100
      episode_length: 200
      action_bound: 1.5
groups:
  main:
    tasks: [wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1]
profiles:
  smoke:
    steps: 100
    seeds: [0]
tables:
  - name: bad_reward
    caption: "Reward"
    group: main
    algorithms: [td3]  # <- the error's line
    metric: score
    higher_is_better: true
figures:
  - name: bad_curves
    kind: learning_curves
    group: main
