# OpenAI Gym (Grad-CAPS paper §IV-D): HalfCheetah-v5, Humanoid-v5 and
# CarRacing-v3 with SAC × Vanilla, CAPS, Grad-CAPS × 5 seeds.
#
# The paper gives no step budget; the field's standard for these MuJoCo tasks
# is 1M environment steps (SAC's own paper), evaluated every 10k steps on 10
# episodes. SAC's defaults (256×256, lr 3e-4, autotuned α), λ_T = 1.
#
# The tasks are Rust ports checked step for step against gymnasium 1.4.0
# (`make parity`).
#
# CarRacing ("we only train and evaluate on a single map") is SAC from pixels
# (agents/pixel_sac.rs). The paper gives nothing else for it; every choice
# below is NOT IN THE PAPER and follows DrQ (Kostrikov et al. 2021) where DrQ
# has one: map seed 0, action repeat 2, 3 stacked 96×96 RGB frames (the
# observation as gymnasium draws it, not cropped), DrQ's encoder (4 convolutions
# of 32 channels, feature 50, layer norm, tanh), 1024×1024 heads, batch 128,
# learning rates 1e-3, τ 0.01, initial α 0.1, actor and target updates every
# 2 steps, no augmentation (one map; `augment_pad: 4` turns DrQ's shift on),
# 1000 random steps, a 100k replay (15.5 GiB of pixels: one run per 24 GiB
# machine), 250k agent steps = 500k frames = 500 episodes, evaluated every
# 10k steps on 10 episodes of the same map.
experiment: gym
title: "OpenAI Gym (§IV-D, Table V)"
description: >
  Gymnasium MuJoCo tasks with SAC without a smoothness term, with CAPS and
  with Grad-CAPS (paper §IV-D, Table V "Results of SAC agent ... OpenAI Gym").

defaults:
  steps: 1000000
  learning_starts: 5000
  buffer_size: 1000000
  eval_every: 10000
  eval_episodes: 10
  caps: {lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05}
  grad_caps: {lambda_t: 1.0}

groups:
  main:
    label: "the grid of Table V"
    tasks: [half_cheetah, humanoid]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2, 3, 4]
  # The paper's words: SAC, λ_T = 1, "we only train and evaluate on a single map".
  car_racing:
    tasks: [car_racing]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2, 3, 4]        # not in paper (its table has no spread)
    settings:
      steps: 250000               # not in paper: agent steps (500k frames, 500 episodes)
      learning_starts: 1000       # not in paper (DrQ)
      buffer_size: 100000         # not in paper (DrQ)
      sac:
        hidden: [1024, 1024]      # not in paper (DrQ)
        batch_size: 128           # not in paper (DrQ)
        actor_lr: 1.0e-3          # not in paper (DrQ)
        critic_lr: 1.0e-3         # not in paper (DrQ)
        alpha_lr: 1.0e-4          # not in paper (DrQ)
        tau: 0.01                 # not in paper (DrQ)
        alpha: 0.1                # not in paper (DrQ's initial temperature)
        # not in paper (DrQ's encoder and schedule; augment_pad: 4 is DrQ's random shift)
        encoder: {filters: 32, layers: 4, feature_dim: 50, augment_pad: 0, actor_update_every: 2, target_update_every: 2}
      # not in paper: the map, and DrQ-style action repeat and frame stack
      tasks: {car_racing: {map_seed: 0, action_repeat: 2, frame_stack: 3}}
  # CarRacing in CI: a few hundred steps with a small encoder (the pipeline, not learning).
  car_racing_smoke:
    only_in: [smoke]
    tasks: [car_racing]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0]
    settings:
      steps: 300
      learning_starts: 100
      eval_every: 150
      eval_episodes: 1
      buffer_size: 1000
      sac:
        hidden: [32, 32]
        batch_size: 8
        encoder: {filters: 8, layers: 2, feature_dim: 16, augment_pad: 4}
      tasks: {car_racing: {map_seed: 0, action_repeat: 2, frame_stack: 3}}

profiles:
  # HalfCheetah and Humanoid × SAC × the three regularisers at 100k steps with 3 seeds
  # (Table V's MuJoCo columns; CarRacing needs a GPU or a cluster), into its own folder:
  #   bench-suite run experiments/gym.yaml --profile grid100k --results reports/results/grid100k --jobs 2
  grid100k:
    groups: [main]
    steps: 100000
    seeds: [0, 1, 2]
  # Every combination once, briefly, with 64×64 networks; CarRacing as its smoke group says.
  smoke:
    groups: [main, car_racing_smoke]
    steps: 3000
    learning_starts: 1000
    eval_every: 1000
    eval_episodes: 2
    hidden: [64, 64]
    seeds: [0]

tables:
  - name: gym_reward
    caption: "The average reward on OpenAI Gym environments, SAC (higher is better)"
    group: main
    column_groups: [car_racing, car_racing_smoke]
    metric: score
    higher_is_better: true
    decimals: 0
  - name: gym_fluctuation
    caption: "Action fluctuation on OpenAI Gym environments, SAC, in units of 10⁻² (lower is smoother)"
    group: main
    column_groups: [car_racing, car_racing_smoke]
    metric: fluctuation
    higher_is_better: false
    scale: 100.0
    decimals: 2
  - name: gym_smoothness
    caption: "Smoothness on OpenAI Gym environments, SAC: the CAPS paper's frequency-weighted smoothness Sm, as CAPS's code computes it, in units of 10⁻³ (lower is smoother)"
    group: main
    metric: smoothness
    higher_is_better: false
    scale: 1000.0
    decimals: 2
  - name: gym_reward_fresh
    caption: "OpenAI Gym, SAC: the best policy re-evaluated on 10 fresh episodes (not selected on them)"
    group: main
    metric: score_on_fresh_seeds
    higher_is_better: true
    decimals: 0
  - name: gym_reward_final
    caption: "OpenAI Gym, SAC: the final policy's average reward"
    group: main
    metric: final_score
    higher_is_better: true
    decimals: 0

# SAC's evaluation return against training steps, mean and 95 % band over seeds.
figures:
  - {name: gym_learning_curves, kind: learning_curves, group: main}
