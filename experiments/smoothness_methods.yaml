# Every published smoothness method on one grid: SAC with each method on the
# wave task (both waves, 20k steps, 10 seeds, the wave tracking experiment's
# settings) and the four DMControl tasks (100k steps, 3 seeds, the grid100k
# profile's settings), side by side. Each method's constants come from its
# source and are fixed here before the first run:
#
# - CAPS and Grad-CAPS at the Grad-CAPS paper's λ_T = 1, in the paper's norm
#   forms (`main` groups) and squared as CAPS's code squares CAPS's
#   (`squared` groups).
# - CAPS as AIRLABkhu/ASAP runs it (`caps_asap` groups): both terms,
#   `½·mean_i Δ_i²` (its `0.5·mse_loss`), s̃ ~ N(s, 0.2²), λ_T 0.1, λ_S 0.5:
#   the SAC settings of the ASAP paper (its code's defaults are λ_T 0.01,
#   λ_S 0.05; the paper's are the ones it reports).
# - L2C2 (Kobayashi 2022) as ASAP's `sac/models/l2c2_sac.py` runs it, at the
#   ASAP paper's SAC settings: upper λ 10, lower λ 0.1, σ 1; its β 0.1
#   weighs a critic term the suite does not have, and the policy's change
#   is measured on the deterministic action (bench-suite/src/regularisers/l2c2.rs).
#
# - ASAP (Kwak & Hwang 2026) as AIRLABkhu/ASAP's `sac/models/asap_sac.py`
#   runs it: a predictor head on the actor's torso and a Polyak copy of the
#   actor (τ 0.01), at the SAC settings of its `sac/tests/modules/params.py`
#   for reacher and walker, the tasks it shares with this grid: λ_T 0.5,
#   λ_S 5, λ_P 2; the code's temporal term (`main` groups) and the paper's
#   (`asap_paper` groups), which differ (bench-suite/src/regularisers/asap.rs).
# - Spectral normalisation (Miyato et al. 2018), "local SN" on the actor's
#   output layer (the mean head) as Christmann et al. 2024 apply it to a
#   policy, power iteration as PyTorch's `spectral_norm` (15 iterations at
#   the start, then one per update); no constant to choose.
#
# - LipsNet (Song et al. 2023), LipsNet-L as ASAP's `sac/models/lips_sac.py`
#   builds its SAC actor, at that file's defaults (`LipsSAC`): λ 1e-5 on
#   mean K², ε 1e-4, K_init 50, f of SAC's widths (ASAP: [256, 256]), K of
#   [32]. The mean squashed once by SAC's tanh, as the LipsNet paper writes
#   its policy (`main` groups), and first by LipsNet's own tanh as the ASAP
#   code does (`lipsnet_asap` groups), which differ
#   (bench-suite/src/nn/lipsnet.rs).
#
# Vanilla, CAPS and Grad-CAPS in the norm forms and the DMControl squared forms
# are the same computations as runs of the grid (`grid100k`), of the loss-form
# experiment (`short`) and of the wave experiment (`full`): `--reuse-from` takes
# those results (made with the portable kernels) instead of training them again.
#
#   bench-suite plan experiments/smoothness_methods.yaml --results reports/results/methods \
#     --reuse-from reports/results/grid100k --reuse-from reports/results/short --reuse-from reports/results/full
#   bench-suite run experiments/smoothness_methods.yaml --results reports/results/methods --jobs 2 \
#     --reuse-from reports/results/grid100k --reuse-from reports/results/short --reuse-from reports/results/full
experiment: smoothness_methods
title: "Smoothness methods side by side (SAC)"
description: >
  SAC with each published smoothness method, each at its source's constants,
  on the wave task and the four DMControl tasks of Tables III and IV.

defaults:
  steps: 100000
  learning_starts: 5000
  buffer_size: 1000000
  eval_every: 10000
  eval_episodes: 10
  caps: {lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05}
  grad_caps: {lambda_t: 1.0}
  l2c2: {lambda_upper: 10.0, lambda_lower: 0.1, sigma: 1.0}
  asap: {lambda_t: 0.5, lambda_s: 5.0, lambda_p: 2.0, tau: 0.01, temporal: code, epsilon: 1.0e-4}
  spectral_norm: {layers: output}
  lipsnet: {lambda: 1.0e-5, eps: 1.0e-4, k_init: 50.0, k_hidden: [32], global: false, mean: paper}

groups:
  dmc_main:
    label: "each at its source's constants"
    tasks: [reacher_easy, cartpole_swingup, walker_run, ball_in_cup_catch]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps, l2c2, asap, spectral_norm, lipsnet]
    seeds: [0, 1, 2]
  dmc_squared:
    label: "squared forms"
    tasks: [reacher_easy, cartpole_swingup, walker_run, ball_in_cup_catch]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    seeds: [0, 1, 2]
    settings:
      caps: {lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05, reduction: squared}
      grad_caps: {lambda_t: 1.0, reduction: squared}
  dmc_caps_asap:
    label: "CAPS as ASAP runs it"
    tasks: [reacher_easy, cartpole_swingup, walker_run, ball_in_cup_catch]
    algorithms: [sac]
    regularisers: [caps]
    seeds: [0, 1, 2]
    settings:
      caps: {lambda_t: 0.1, lambda_s: 0.5, sigma: 0.2, reduction: asap}
  dmc_asap_paper:
    label: "ASAP with its paper's temporal term"
    tasks: [reacher_easy, cartpole_swingup, walker_run, ball_in_cup_catch]
    algorithms: [sac]
    regularisers: [asap]
    seeds: [0, 1, 2]
    settings:
      asap: {lambda_t: 0.5, lambda_s: 5.0, lambda_p: 2.0, tau: 0.01, temporal: paper, epsilon: 1.0e-4}
  dmc_lipsnet_asap:
    label: "LipsNet with the ASAP code's mean"
    tasks: [reacher_easy, cartpole_swingup, walker_run, ball_in_cup_catch]
    algorithms: [sac]
    regularisers: [lipsnet]
    seeds: [0, 1, 2]
    settings:
      lipsnet: {lambda: 1.0e-5, eps: 1.0e-4, k_init: 50.0, k_hidden: [32], global: false, mean: asap}
  wave_main:
    label: "wave task, each at its source's constants"
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps, l2c2, asap, spectral_norm, lipsnet]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    settings:
      steps: 20000
      learning_starts: 1000
      eval_every: 2000
      sac: {hidden: [64, 64]}
  wave_squared:
    label: "wave task, squared forms"
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    settings:
      steps: 20000
      learning_starts: 1000
      eval_every: 2000
      sac: {hidden: [64, 64]}
      caps: {lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05, reduction: squared}
      grad_caps: {lambda_t: 1.0, reduction: squared}
  wave_caps_asap:
    label: "wave task, CAPS as ASAP runs it"
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [caps]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    settings:
      steps: 20000
      learning_starts: 1000
      eval_every: 2000
      sac: {hidden: [64, 64]}
      caps: {lambda_t: 0.1, lambda_s: 0.5, sigma: 0.2, reduction: asap}
  wave_asap_paper:
    label: "wave task, ASAP with its paper's temporal term"
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [asap]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    settings:
      steps: 20000
      learning_starts: 1000
      eval_every: 2000
      sac: {hidden: [64, 64]}
      asap: {lambda_t: 0.5, lambda_s: 5.0, lambda_p: 2.0, tau: 0.01, temporal: paper, epsilon: 1.0e-4}
  wave_lipsnet_asap:
    label: "wave task, LipsNet with the ASAP code's mean"
    tasks: [wave_square, wave_cosine]
    algorithms: [sac]
    regularisers: [lipsnet]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    settings:
      steps: 20000
      learning_starts: 1000
      eval_every: 2000
      sac: {hidden: [64, 64]}
      lipsnet: {lambda: 1.0e-5, eps: 1.0e-4, k_init: 50.0, k_hidden: [32], global: false, mean: asap}

profiles:
  # Every group once, briefly, with small networks: that each method runs.
  smoke:
    steps: 2000
    learning_starts: 500
    eval_every: 1000
    eval_episodes: 2
    hidden: [32, 32]
    seeds: [0]

tables:
  - name: methods_dmc_reward
    caption: "SAC on DMControl at 100k steps with each smoothness method, average reward (higher is better)"
    group: dmc_main
    more_groups: [dmc_squared, dmc_caps_asap, dmc_asap_paper, dmc_lipsnet_asap]
    metric: score
    higher_is_better: true
    decimals: 1
    aggregate_normaliser: 0.001
    leaderboard: true
  - name: methods_dmc_fluctuation
    caption: "SAC on DMControl at 100k steps with each smoothness method, action fluctuation in units of 10⁻² (lower is smoother)"
    group: dmc_main
    more_groups: [dmc_squared, dmc_caps_asap, dmc_asap_paper, dmc_lipsnet_asap]
    metric: fluctuation
    higher_is_better: false
    scale: 100.0
    decimals: 2
  - name: methods_dmc_smoothness
    caption: "SAC on DMControl at 100k steps with each smoothness method, CAPS's Sm (lower is smoother)"
    group: dmc_main
    more_groups: [dmc_squared, dmc_caps_asap, dmc_asap_paper, dmc_lipsnet_asap]
    metric: smoothness
    higher_is_better: false
    decimals: 3
  - name: methods_wave_reward
    caption: "SAC on the wave task at 20k steps with each smoothness method, average reward (higher is better)"
    group: wave_main
    more_groups: [wave_squared, wave_caps_asap, wave_asap_paper, wave_lipsnet_asap]
    metric: score
    higher_is_better: true
    decimals: 2
  - name: methods_wave_fluctuation
    caption: "SAC on the wave task at 20k steps with each smoothness method, action fluctuation (lower is smoother)"
    group: wave_main
    more_groups: [wave_squared, wave_caps_asap, wave_asap_paper, wave_lipsnet_asap]
    metric: fluctuation
    higher_is_better: false
    decimals: 4
  - name: methods_wave_smoothness
    caption: "SAC on the wave task at 20k steps with each smoothness method, CAPS's Sm (lower is smoother)"
    group: wave_main
    more_groups: [wave_squared, wave_caps_asap, wave_asap_paper, wave_lipsnet_asap]
    metric: smoothness
    higher_is_better: false
    decimals: 4

figures:
  - {name: methods_dmc_learning_curves, kind: learning_curves, group: dmc_main}
  - {name: methods_dmc_aggregates, kind: aggregate_intervals, group: dmc_main, normaliser: 0.001}
