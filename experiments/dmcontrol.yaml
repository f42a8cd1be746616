# DMControl (Grad-CAPS paper §IV-C, Tables III and IV): cartpole-swingup,
# reacher-easy, ball_in_cup-catch and walker-run × SAC, TD3, DDPG, D4PG ×
# Vanilla, CAPS, Grad-CAPS × 5 seeds = 240 runs.
#
# The paper gives no step budget; the field's standard for DMControl
# state-based tasks is 500k environment steps (action repeat 1), evaluated
# every 10k steps on 10 episodes; the score is the best evaluation.
# Hyperparameters are each algorithm's defaults (SAC: Haarnoja et al.;
# TD3: Fujimoto et al. with CleanRL's 3e-4 learning rates; DDPG: the TD3
# paper's re-tuned variant; D4PG: Acme's), 256×256 networks, λ_T = 1.
#
# The tasks are Rust ports checked step for step against dm_control 1.0.50
# (`make parity`). The smoke profile runs all 48 combinations once, briefly:
# it checks that everything runs; at its settings but 10k steps, SAC on
# cartpole-swingup must beat the zero action (tests/learning.rs).
#
# The grid100k profile is what the committed tables hold: the full profile's
# networks and hyperparameters (256×256, batch 256, λ_T = 1) at 100k steps, every
# cell of Tables III and IV with seeds 0–2 (`plan --profile grid100k`; one cell
# is a `--only` list away, see `plan`). At 100k steps the spread between seeds
# is as large as the regularisers' effects the paper reports: read the intervals.
experiment: dmcontrol
title: "DMControl (§IV-C, Tables III and IV)"
description: >
  DMControl tasks with four off-policy algorithms, each without a smoothness
  term (Vanilla), with CAPS and with Grad-CAPS (paper Tables III and IV).

defaults:
  steps: 500000
  learning_starts: 5000
  buffer_size: 1000000
  eval_every: 10000
  eval_episodes: 10
  caps: {lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05}
  grad_caps: {lambda_t: 1.0}
  # DMControl rewards are in [0, 1] per step: discounted values lie in
  # [0, 100]; Acme's D4PG support ±150 covers them. The networks are Acme's
  # D4PG networks (the default `torso: layer_norm`): LayerNorm and tanh after
  # the first layer, ELU after the second, the policy's last layer near zero,
  # at the suite's 256×256; ∂Q/∂a clipped at ±1 as Acme does. The ReLU
  # networks these tables first had, even with a near-zero last layer, froze
  # in 7 of 24 grid100k runs: the output tanh saturated within 5000 updates
  # (pre-tanh −5.8 … −8.7), the objective's gradient fell to 0 while the
  # critic's pull stayed (README, "D4PG"). One update per environment step,
  # as every algorithm of the tables (Acme: 32 samples per insert with
  # batch 256, 1/8 of an update per step): the tables compare algorithms at
  # one budget of updates.
  #
  # The rule for these networks, fixed before their first grid100k run: they
  # stay the D4PG default if D4PG Vanilla's mean best evaluation over seeds
  # 0–2 is at least the ReLU networks' on cartpole-swingup (652.7: 852.6 and
  # 452.8, seeds 0–1) and on reacher-easy (414.0: 815.9 and 12.1), and no
  # Vanilla run collapses (‡); otherwise the default goes back to the ReLU
  # networks. Either way every run is reported, with the head's saturation.
  # Outcome: kept (Vanilla means 843.4 and 904.0 over seeds 0–2, none collapsed;
  # reports/FINDINGS.md).
  d4pg: {v_min: -150.0, v_max: 150.0, actors: 4}

groups:
  main:
    label: "the grid of Tables III–IV"
    tasks: [reacher_easy, cartpole_swingup, walker_run, ball_in_cup_catch]
    algorithms: [sac, td3, ddpg, d4pg]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2, 3, 4]

  # Which loss is Grad-CAPS? The paper writes both terms as unsquared norms with
  # λ_T = 1 "as in CAPS"; CAPS's own code squares its term (λ·½‖Δ‖², batch mean).
  # On walker-run every norm-form run of the grid's SAC holds one constant action and
  # lies on the floor. These groups run, at the grid's budget and beside its SAC
  # norm-form runs: CAPS in its authors' squared form and Grad-CAPS in the squared
  # analogue of the paper's form (½‖Δa_t − Δa_{t+1}‖²·tanh(‖1/(δ_t + ε)‖)), λ_T = 1
  # (a second full SAC table), and on walker-run the norm forms at λ_T = 0.1 and 0.01,
  # to find the weight below which the walker moves. Constants are fixed before any
  # run: the grid's SAC, only the form or λ_T changed.
  #   bench-suite run experiments/dmcontrol.yaml --profile forms --results reports/results/short --jobs 2
  forms_squared:
    label: "squared forms"
    only_in: [forms]
    tasks: [walker_run, reacher_easy, cartpole_swingup, ball_in_cup_catch]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    seeds: [0, 1, 2]
    settings:
      caps: {lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05, reduction: squared}
      grad_caps: {lambda_t: 1.0, reduction: squared}
  # The grid's walker-run SAC norm-form runs of seed 0 (the same computations as
  # main's), in the forms folder beside the other forms, for the force-balance figure.
  forms_walker_forces:
    label: "norm forms, forces recorded"
    only_in: [forms]
    tasks: [walker_run]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    seeds: [0]
  # One group per λ_T, so that a table's row is one weight.
  forms_walker_lambda_0p1:
    label: "norm forms, λ_T = 0.1"
    only_in: [forms]
    tasks: [walker_run]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    seeds: [0, 1, 2]
    lambda_t: [0.1]
  forms_walker_lambda_0p01:
    label: "norm forms, λ_T = 0.01"
    only_in: [forms]
    tasks: [walker_run]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    seeds: [0, 1, 2]
    lambda_t: [0.01]

  # The walker question at the field's budget (the walker500k profile): does any reading
  # of Grad-CAPS reach the paper's walker-run numbers (SAC Vanilla 559.1, CAPS 498.4,
  # Grad-CAPS 561.2) at 500k steps, the standard budget of state-based DMControl (the
  # paper states none), and does a run that holds one action at 100k ever recover?
  # Constants fixed before the first run: the grid's SAC (256×256, batch 256, 5000
  # random steps, one update per step), λ_T = 1 as the paper says; only the budget is
  # the field's. CAPS's norm form at λ_T = 1 is in, since it freezes the walker as
  # Grad-CAPS's does: `plan --profile walker500k` puts the 15 runs at 28.4 core-hours
  # (the 12 without it at 22.7).
  walker500k_norm:
    label: "the paper's norm forms, 500k steps"
    only_in: [walker500k]
    tasks: [walker_run]
    algorithms: [sac]
    regularisers: [vanilla, caps, grad_caps]
    seeds: [0, 1, 2]
  walker500k_squared:
    label: "squared forms, 500k steps"
    only_in: [walker500k]
    tasks: [walker_run]
    algorithms: [sac]
    regularisers: [caps, grad_caps]
    seeds: [0, 1, 2]
    settings:
      caps: {lambda_t: 1.0, lambda_s: 0.0, sigma: 0.05, reduction: squared}
      grad_caps: {lambda_t: 1.0, reduction: squared}

  # The ReLU networks' last-layer initialisation on cartpole-swingup, D4PG
  # Vanilla seed 0 for 20k steps (the d4pg_init profile): with PyTorch's last
  # layer the output tanh saturates and the policy holds one action within
  # 20k steps; with a near-zero one it does not that early (the grid's 100k
  # runs froze later). A diagnosis of one seed, not a result.
  d4pg_default_init:
    label: "D4PG, default last layer"
    only_in: [d4pg_init]
    tasks: [cartpole_swingup]
    algorithms: [d4pg]
    regularisers: [vanilla]
    seeds: [0]
    settings:
      d4pg: {v_min: -150.0, v_max: 150.0, actors: 4, torso: relu, dqda_clipping: null}
  d4pg_near_zero_init:
    label: "D4PG, near-zero last layer"
    only_in: [d4pg_init]
    tasks: [cartpole_swingup]
    algorithms: [d4pg]
    regularisers: [vanilla]
    seeds: [0]
    settings:
      d4pg: {v_min: -150.0, v_max: 150.0, actors: 4, torso: relu, final_layer_init: 1.0e-4, dqda_clipping: null}

  # The saturated head of the ReLU networks, recorded: grid100k's D4PG CAPS
  # seed 0 on cartpole-swingup with the settings it had on the ReLU networks
  # (reports/archive/grid100k-d4pg-relu/), 30k steps, its learner points
  # holding the head's saturation (the d4pg_saturation profile). A
  # diagnosis of one run, beside the same cell on Acme's networks.
  d4pg_relu_saturation:
    label: "D4PG, ReLU networks"
    only_in: [d4pg_saturation]
    tasks: [cartpole_swingup]
    algorithms: [d4pg]
    regularisers: [caps]
    seeds: [0]
    settings:
      d4pg: {v_min: -150.0, v_max: 150.0, actors: 4, torso: relu, final_layer_init: 1.0e-4, dqda_clipping: null}

profiles:
  # Every cell of Tables III and IV at 100k steps with 3 seeds (the main groups: SAC, TD3,
  # DDPG, D4PG × Vanilla, CAPS, Grad-CAPS × the four tasks), the paper's norm forms at
  # λ_T = 1, into its own folder so that budgets never mix in one table:
  #   bench-suite run experiments/dmcontrol.yaml --profile grid100k --results reports/results/grid100k --jobs 2
  grid100k:
    groups: [main]
    steps: 100000
    eval_every: 10000
    seeds: [0, 1, 2]
  # D4PG's two initialisations (the groups above), into the short folder:
  #   bench-suite run experiments/dmcontrol.yaml --profile d4pg_init --results reports/results/short --jobs 2
  d4pg_init:
    groups: [d4pg_default_init, d4pg_near_zero_init]
    steps: 20000
    eval_every: 5000
    eval_episodes: 5
  # The ReLU networks' saturation (the group above), into the short folder:
  #   bench-suite run experiments/dmcontrol.yaml --profile d4pg_saturation --results reports/results/short --jobs 1
  d4pg_saturation:
    groups: [d4pg_relu_saturation]
    steps: 30000
    eval_every: 10000
  # The loss-form experiment's 38 runs (the groups above), into the short folder.
  forms:
    groups: [forms_squared, forms_walker_forces, forms_walker_lambda_0p1, forms_walker_lambda_0p01]
    steps: 100000
    eval_every: 10000
  # The walker question at 500k steps (the groups above), into its own folder:
  #   bench-suite run experiments/dmcontrol.yaml --profile walker500k --results reports/results/walker500k --jobs 2
  # Its norm-form runs are the grid's walker-run SAC runs trained on: where those were run
  # with `--keep-end-checkpoint`, `--continue-from <their results folder>` starts each
  # 500k-step run at their step 100000, to the same result as from the first step.
  walker500k:
    groups: [walker500k_norm, walker500k_squared]
    steps: 500000
    eval_every: 10000
    eval_episodes: 10
  # Every combination once, with 64×64 networks, for 3000 steps (2000
  # updates, three evaluations): it checks that each runs and reports, not
  # that it learns (tests/learning.rs does).
  smoke:
    steps: 3000
    learning_starts: 1000
    eval_every: 1000
    eval_episodes: 2
    hidden: [64, 64]
    seeds: [0]

tables:
  - name: dmc_reward
    caption: "The average reward on DMControl (higher is better)"
    group: main
    metric: score
    higher_is_better: true
    decimals: 2
    aggregate_normaliser: 0.001
  - name: dmc_fluctuation
    caption: "Action fluctuation on DMControl, in units of 10⁻² (lower is smoother)"
    group: main
    metric: fluctuation
    higher_is_better: false
    scale: 100.0
    decimals: 2
  - name: dmc_smoothness
    caption: "Smoothness on DMControl: the CAPS paper's frequency-weighted smoothness Sm, as CAPS's code computes it, in units of 10⁻³ (lower is smoother), beside the fluctuation table"
    group: main
    metric: smoothness
    higher_is_better: false
    scale: 1000.0
    decimals: 2
  - name: dmc_reward_fresh
    caption: "DMControl: the best policy re-evaluated on 10 fresh episodes (not selected on them)"
    group: main
    metric: score_on_fresh_seeds
    higher_is_better: true
    decimals: 1
  - name: dmc_reward_final
    caption: "DMControl: the final policy's average reward"
    group: main
    metric: final_score
    higher_is_better: true
    decimals: 1

  # The loss-form experiment: the grid's SAC rows (the paper's norm forms, λ_T = 1) beside
  # the squared forms and the norm forms at smaller λ_T (walker-run).
  - name: dmc_walker500k_reward
    caption: "SAC on walker-run at 500k steps, average reward (higher is better): the paper's norm forms at λ_T = 1, then the squared forms (CAPS's code's, and the paper's Grad-CAPS form squared) at λ_T = 1; the paper's walker-run column beside it"
    group: walker500k_norm
    algorithms: [sac]
    more_groups: [walker500k_squared]
    paper_table: dmc_reward
    metric: score
    higher_is_better: true
    decimals: 1
  - name: dmc_walker500k_fluctuation
    caption: "SAC on walker-run at 500k steps, action fluctuation in units of 10⁻² (lower is smoother; a constant action scores 0), rows as in the reward table"
    group: walker500k_norm
    algorithms: [sac]
    more_groups: [walker500k_squared]
    paper_table: dmc_fluctuation
    metric: fluctuation
    higher_is_better: false
    scale: 100
    decimals: 2
  - name: dmc_forms_reward
    caption: "SAC at 100k steps by the smoothness loss's form and weight, average reward (higher is better): first the paper's norm forms at λ_T = 1 (the grid's SAC rows), then CAPS's code's squared form and the paper's Grad-CAPS form squared (λ_T = 1), and on walker-run the norm forms at λ_T = 0.1 and 0.01"
    paper_table: dmc_reward
    group: main
    algorithms: [sac]
    more_groups: [forms_squared, forms_walker_forces, forms_walker_lambda_0p1, forms_walker_lambda_0p01]
    metric: score
    higher_is_better: true
    decimals: 1
  - name: dmc_forms_fluctuation
    caption: "SAC at 100k steps by the smoothness loss's form and weight, action fluctuation in units of 10⁻² (lower is smoother; a constant action scores 0), rows as in the reward table"
    paper_table: dmc_fluctuation
    group: main
    algorithms: [sac]
    more_groups: [forms_squared, forms_walker_forces, forms_walker_lambda_0p1, forms_walker_lambda_0p01]
    metric: fluctuation
    higher_is_better: false
    scale: 100.0
    decimals: 2
  - name: dmc_forms_smoothness
    caption: "SAC at 100k steps by the smoothness loss's form and weight, the CAPS paper's Sm in units of 10⁻³ (lower is smoother), rows as in the reward table"
    group: main
    algorithms: [sac]
    more_groups: [forms_squared, forms_walker_forces, forms_walker_lambda_0p1, forms_walker_lambda_0p01]
    metric: smoothness
    higher_is_better: false
    scale: 1000.0
    decimals: 2

# Performance profiles (rliable's score distributions): the fraction of runs of every
# task whose best evaluation, ÷ 1000, is above τ; one panel per algorithm.
figures:
  - {name: dmc_walker500k_learning_curves, kind: learning_curves, group: walker500k_norm}
  - name: dmc_walker500k_forces
    kind: actor_forces
    group: walker500k_norm
    more_groups: [walker500k_squared]
  - {name: dmc_profiles, kind: performance_profile, group: main, normaliser: 0.001}
  # rliable's interval estimates (IQM, mean, optimality gap) of the best returns ÷ 1000.
  - {name: dmc_aggregates, kind: aggregate_intervals, group: main, normaliser: 0.001}
  # Each algorithm's evaluation return against training steps per task, mean and 95 % band over seeds.
  - {name: dmc_learning_curves_sac, kind: learning_curves, group: main, algorithms: [sac]}
  - {name: dmc_learning_curves_td3, kind: learning_curves, group: main, algorithms: [td3]}
  - {name: dmc_learning_curves_ddpg, kind: learning_curves, group: main, algorithms: [ddpg]}
  - {name: dmc_learning_curves_d4pg, kind: learning_curves, group: main, algorithms: [d4pg]}
  # The actor's force balance on walker-run under each form and weight: whether the
  # regulariser's gradient or the critic's steers the actor.
  - name: dmc_forms_walker_forces
    kind: actor_forces
    group: forms_walker_forces
    more_groups: [forms_squared, forms_walker_lambda_0p1, forms_walker_lambda_0p01]
    tasks: [walker_run]
