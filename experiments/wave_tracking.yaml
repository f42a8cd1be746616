# Trajectory tracking (Grad-CAPS paper §IV-B "Trajectory Tracking"): SAC with no
# regulariser, CAPS and Grad-CAPS on a square and a cosine wave, 10 seeds; the
# λ_T ablation (λ_T from 0.05 to 3.0, 3 seeds) for CAPS and Grad-CAPS; the main
# comparison once more on the task's other reading; and the action-scale test
# the paper motivates but never runs (amplitude 0.1, 1, 10).
#
# The task. §IV-B gives the state [dist_t, pos_t] and says the square wave tests
# expressiveness, the cosine wave smoothness. Those sentences hold only if the
# next target point is determined by the state: here pos_t is where along the
# wave's axis the agent is (one period = [0, 1)) and dist_t the signed offset
# from its point (its last prediction) to the target point (`state: phase`, the
# default). A perfect policy then scores 0, and the square wave asks for a jump
# at a known position. The other reading, pos_t = the agent's last prediction
# (`state: prediction`), hides the wave's direction, and every agent learns the
# one-step lag (−8.00 on both waves); it is the `main_prediction_state` group.
# envs/src/wave.rs says why in full.
#
# The paper gives no budget, network size or task constants for this toy task.
# Chosen before any run of this reading, and not changed after: 20k environment
# steps (100 episodes of 200 steps), 1k random warm-up steps, evaluation every
# 2k steps on 10 episodes, 64×64 networks (the state has 2 dimensions and the
# action 1), A = 1, P = 100, 200 steps per episode, actions in [−1.5, 1.5].
experiment: wave_tracking
title: "Wave tracking (§IV-B, Table II)"
description: >
  Trajectory tracking of a square and a cosine wave with SAC (paper §IV-B, Table II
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
    reduction: norm              # norm | squared (the norm squared) | squared_elementwise | asap (AIRLABkhu/ASAP's form; set epsilon: 1.0e-4)
    detach_weight: false
  tasks:
    wave:
      state: phase                 # phase | prediction (the other reading, see above)
      amplitude: 1.0
      period: 100
      episode_length: 200
      action_bound: 1.5
      random_phase: true

groups:
  main:
    label: "A = 1"
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  lambda_ablation:
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    lambda_t: [0.05, 0.1, 0.3, 0.5, 1.0, 2.0, 3.0]
    seeds: [0, 1, 2]
  # The task's other reading (pos = the last prediction), 5 seeds.
  main_prediction_state:
    label: "pos = last prediction"
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2, 3, 4]
    settings:
      tasks: {wave: {state: prediction, amplitude: 1.0, period: 100, episode_length: 200, action_bound: 1.5, random_phase: true}}
  # Action scale (§III's motivation for displacement normalisation): the
  # amplitude and the action bound scaled together; λ_T = 1, 3 seeds
  # (amplitude 1 is the `main` group).
  scale_amplitude_0_1:
    label: "A = 0.1"
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2]
    settings:
      tasks: {wave: {amplitude: 0.1, action_bound: 0.15}}
  scale_amplitude_10:
    label: "A = 10"
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2]
    settings:
      tasks: {wave: {amplitude: 10.0, action_bound: 15.0}}

  # The main comparison at five times the budget, 100k steps (500 episodes), in
  # its own profile and results folder (reports/results/long/). Why: at 20k steps
  # Vanilla is still improving on the square wave (a 100k-step Vanilla run
  # reached −4.60 and −4.84 where the 20k table has −7.5; README), so the 20k
  # table may compare unfinished learners. Chosen before any regularised run at
  # this budget; nothing else changes.
  main_100k:
    label: "100k steps"
    only_in: [long]
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]

  # The loss-form experiment (experiments/dmcontrol.yaml says why): main_100k once
  # more with CAPS in its authors' squared form (λ·½‖Δ‖², batch mean) and Grad-CAPS
  # in the paper's form squared (½‖Δa_t − Δa_{t+1}‖²·tanh(‖1/(δ_t + ε)‖)), λ_T = 1,
  # 10 seeds, into the long folder beside main_100k's norm-form runs. Constants are
  # main_100k's, only the form changed, fixed before any run:
  #   bench-suite run experiments/wave_tracking.yaml --profile forms --results reports/results/long --jobs 2
  forms_squared_100k:
    label: "squared forms, 100k steps"
    only_in: [forms]
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    settings:
      caps: {lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05, reduction: squared}
      grad_caps: {lambda_t: 1.0, epsilon: 1.0e-6, normalisation: tanh, reduction: squared, detach_weight: false}

profiles:
  # The main comparison at 100k steps (see `main_100k`).
  long:
    groups: [main_100k]
    steps: 100000
  # The loss-form experiment's 40 wave runs (see `forms_squared_100k`).
  forms:
    groups: [forms_squared_100k]
    steps: 100000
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
    caption: "Trajectory tracking, average reward (higher is better), the paper's Table II beside ours for reading only: the paper gives no amplitude, period or episode length, so its task's constants are not ours"
    group: main
    metric: score
    higher_is_better: true
    decimals: 2
  - name: wave_fluctuation
    caption: "Trajectory tracking, action fluctuation (lower is smoother), the paper's Table II beside ours for reading only: the paper gives no amplitude, period or episode length, so its task's constants are not ours"
    group: main
    metric: fluctuation
    higher_is_better: false
    decimals: 4
  - name: wave_smoothness
    caption: "Trajectory tracking, smoothness: the CAPS paper's frequency-weighted smoothness Sm, as CAPS's code computes it, in units of 10⁻³ (lower is smoother)"
    group: main
    metric: smoothness
    higher_is_better: false
    scale: 1000.0
    decimals: 3
  - name: wave_100k_reward
    caption: "Trajectory tracking at 100k steps (the long profile), average reward (higher is better), the paper's Table II beside ours for reading only: the paper gives no amplitude, period or episode length, so its task's constants are not ours"
    group: main_100k
    paper_table: wave_reward
    metric: score
    higher_is_better: true
    decimals: 2
  - name: wave_100k_fluctuation
    caption: "Trajectory tracking at 100k steps (the long profile), action fluctuation (lower is smoother), the paper's Table II beside ours for reading only: the paper gives no amplitude, period or episode length, so its task's constants are not ours"
    group: main_100k
    paper_table: wave_fluctuation
    metric: fluctuation
    higher_is_better: false
    decimals: 4
  - name: wave_100k_smoothness
    caption: "Trajectory tracking at 100k steps (the long profile), smoothness: the CAPS paper's frequency-weighted smoothness Sm, as CAPS's code computes it, in units of 10⁻³ (lower is smoother)"
    group: main_100k
    metric: smoothness
    higher_is_better: false
    scale: 1000.0
    decimals: 3
  - name: wave_forms_reward
    caption: "Trajectory tracking at 100k steps by the smoothness loss's form, average reward (higher is better): first the paper's norm forms, then the squared forms (CAPS's code's; the paper's Grad-CAPS form squared), λ_T = 1"
    group: main_100k
    more_groups: [forms_squared_100k]
    metric: score
    higher_is_better: true
    decimals: 2
  - name: wave_forms_fluctuation
    caption: "Trajectory tracking at 100k steps by the smoothness loss's form, action fluctuation (lower is smoother)"
    group: main_100k
    more_groups: [forms_squared_100k]
    metric: fluctuation
    higher_is_better: false
    decimals: 4
  - name: wave_lambda_reward
    caption: "λ_T ablation, average reward (higher is better; the paper shows it as a figure)"
    group: lambda_ablation
    metric: score
    higher_is_better: true
    decimals: 2
    by_lambda_t: true
  - name: wave_lambda_fluctuation
    caption: "λ_T ablation, action fluctuation (lower is smoother)"
    group: lambda_ablation
    metric: fluctuation
    higher_is_better: false
    decimals: 4
    by_lambda_t: true
  - name: wave_prediction_state_reward
    caption: "Trajectory tracking with pos = the agent's last prediction (the task's other reading), average reward"
    group: main_prediction_state
    metric: score
    higher_is_better: true
    decimals: 2
  - name: wave_prediction_state_fluctuation
    caption: "Trajectory tracking with pos = the agent's last prediction, action fluctuation"
    group: main_prediction_state
    metric: fluctuation
    higher_is_better: false
    decimals: 4
  - name: wave_scale_reward
    caption: "Action scale: amplitude and action bound scaled together, average reward (λ_T = 1)"
    group: scale_amplitude_0_1
    more_groups: [main, scale_amplitude_10]
    metric: score
    higher_is_better: true
    decimals: 2
  - name: wave_scale_fluctuation
    caption: "Action scale: amplitude and action bound scaled together, action fluctuation (λ_T = 1)"
    group: scale_amplitude_0_1
    more_groups: [main, scale_amplitude_10]
    metric: fluctuation
    higher_is_better: false
    decimals: 4

figures:
  - {name: wave_tracking, kind: tracking, group: main}
  - {name: wave_learning_curves, kind: learning_curves, group: main}
  - {name: wave_100k_tracking, kind: tracking, group: main_100k}
  - {name: wave_100k_learning_curves, kind: learning_curves, group: main_100k}
  - {name: wave_lambda_ablation, kind: lambda_ablation, group: lambda_ablation}
  - {name: wave_lambda_sweep, kind: lambda_sweep, group: lambda_ablation}
  - {name: wave_prediction_state_tracking, kind: tracking, group: main_prediction_state}
  - {name: wave_scale_0_1_tracking, kind: tracking, group: scale_amplitude_0_1}
  - {name: wave_scale_10_tracking, kind: tracking, group: scale_amplitude_10}
