# Trajectory tracking (Grad-CAPS paper §IV "Trajectory Tracking"): SAC with no
# regulariser, CAPS and Grad-CAPS on a square and a cosine wave, 5 seeds; and
# the λ_T ablation (λ_T from 0.05 to 3.0) for CAPS and Grad-CAPS.
#
# The paper gives no budget, network size or task constants for this toy task.
# Chosen here: 20k environment steps (100 episodes of 200 steps), 1k random
# warm-up steps, evaluation every 2k steps on 10 episodes, and 64×64 networks
# (the state has 2 dimensions and the action 1; SAC's standard 256×256 would
# cost several times the update time and was not tried for these tables).
# The task's constants are WaveParams' defaults (envs/src/wave.rs), spelled
# out below.
experiment: wave_tracking
description: >
  Trajectory tracking of a square and a cosine wave with SAC (paper §IV, Table
  "Results of trajectory tracking", Fig. "square/cosine wave", Fig. "λ_T ablation").

defaults:
  steps: 20000
  learning_starts: 1000
  buffer_size: 1000000
  eval_every: 2000
  eval_episodes: 10
  record_episodes: 1
  device: cpu
  sac:
    hidden: [64, 64]
    batch_size: 256
    actor_lr: 3.0e-4
    critic_lr: 3.0e-4
    alpha_lr: 3.0e-4
    gamma: 0.99
    tau: 0.005
    autotune: true
    alpha: 1.0
  caps:
    lambda_t: 1.0      # the paper's λ_T = 1 for every experiment
    lambda_s: 0.0      # "λ_S is ignored in this paper"
    sigma: 0.05
  grad_caps:
    lambda_t: 1.0
    epsilon: 1.0e-6
    normalisation: tanh          # tanh | divide | none
    reduction: norm              # norm | squared_elementwise
    detach_weight: false
  tasks:
    wave:
      amplitude: 1.0
      period: 100
      episode_length: 200
      action_bound: 1.5
      random_phase: true

groups:
  main:
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2, 3, 4]
  lambda_ablation:
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    lambda_t: [0.05, 0.1, 0.3, 0.5, 1.0, 2.0, 3.0]
    seeds: [0]

profiles:
  # Every group, one seed, a tenth of the budget: minutes on 2 cores.
  smoke:
    steps: 3000
    learning_starts: 500
    eval_every: 1000
    eval_episodes: 3
    seeds: [0]
    lambda_t: [0.05, 3.0]

tables:
  - name: wave_reward
    caption: "Trajectory tracking, average reward (higher is better)"
    group: main
    metric: score
    higher_is_better: true
    decimals: 2
  - name: wave_fluctuation
    caption: "Trajectory tracking, action fluctuation (lower is smoother)"
    group: main
    metric: fluctuation
    higher_is_better: false
    decimals: 3
  - name: wave_lambda_reward
    caption: "λ_T ablation, average reward (higher is better; the paper shows it as a figure)"
    group: lambda_ablation
    metric: score
    higher_is_better: true
    decimals: 2
    by_lambda_t: true

figures:
  - {name: wave_tracking, kind: tracking, group: main}
  - {name: wave_learning_curves, kind: learning_curves, group: main}
  - {name: wave_lambda_ablation, kind: lambda_ablation, group: lambda_ablation}
