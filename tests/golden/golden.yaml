# Golden runs: short runs whose result files are committed byte for byte
# (tests/golden/results/), with the fingerprint of the machine that made
# them in their timing sidecars. `tests/golden.rs` reruns them on every
# kernel path this CPU has (GRADCAPS_KERNELS=avx512, avx2, portable) and
# compares the bytes: a machine whose CPU differs from the one that made
# them in vendor or vector width checks that the suite's numerics do not
# depend on the CPU (nn::isa, nn::kernels).
#
# Each run is a few seconds on the fastest path: 2000 steps, updates from
# step 500, 64×64 networks and batches of 64, except the SAC run on
# cartpole-swingup, which has the paper's 256×256 networks (batch 128) for
# 100 updates. The portable path is far slower (a libm call per
# multiply-add): about a minute for the four. One run per algorithm; the regularisers of the paper's
# form with λ_T = 1; and one run per further smoothness method (L2C2, ASAP, spectral normalisation and LipsNet on the wave task; LipsNet's Jacobian passes are held here to the same bits on every path). The D4PG run has the default networks, Acme's LayerNorm torso (its
# LayerNorm, tanh and ELU passes are held here to the same bits on every path).
#
# Remake them (only when the numerics are meant to change, and say why in
# the commit):
#   bench-suite run tests/golden/golden.yaml --results tests/golden/results
# (each run's timing sidecar holds the fingerprint of the machine).
experiment: golden
description: Short runs committed byte for byte, to check that results do not depend on the CPU.

defaults:
  steps: 2000
  learning_starts: 500
  buffer_size: 10000
  eval_every: 1000
  eval_episodes: 2
  sac: {hidden: [64, 64], batch_size: 64}
  td3: {hidden: [64, 64], batch_size: 64}
  d4pg: {hidden: [64, 64], batch_size: 64, v_min: -150.0, v_max: 150.0, actors: 2}
  caps: {lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05}
  grad_caps: {lambda_t: 1.0}

groups:
  wave:
    tasks: [wave_square]
    algorithms: [sac]
    regularisers: [grad_caps]
    seeds: [0]
  cartpole:
    tasks: [cartpole_swingup]
    algorithms: [sac]
    regularisers: [caps]
    seeds: [0]
    settings: {steps: 600, eval_every: 300, sac: {batch_size: 128}}
  td3:
    tasks: [cartpole_swingup]
    algorithms: [td3]
    regularisers: [grad_caps]
    seeds: [0]
  d4pg:
    tasks: [reacher_easy]
    algorithms: [d4pg]
    regularisers: [vanilla]
    seeds: [0]
  l2c2:
    tasks: [wave_square]
    algorithms: [sac]
    regularisers: [l2c2]
    seeds: [0]
  asap:
    tasks: [wave_square]
    algorithms: [sac]
    regularisers: [asap]
    seeds: [0]
  spectral_norm:
    tasks: [wave_square]
    algorithms: [sac]
    regularisers: [spectral_norm]
    seeds: [0]
  lipsnet:
    tasks: [wave_square]
    algorithms: [sac]
    regularisers: [lipsnet]
    seeds: [0]
