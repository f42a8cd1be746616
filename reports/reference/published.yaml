# Published scores of the algorithms this suite implements, on its tasks,
# without any smoothness term: what our Vanilla runs are held against
# (`bench-suite report`: the table "Against published references" and the
# points on the learning-curve figures). Each number is quoted exactly as its
# source prints it; `protocol` says how the source measured it and where that
# differs from ours. Our side of the comparison is always the evaluation
# curve's point at the same number of environment steps (the mean over that
# evaluation's episodes, then over seeds), never the best of the curve.
#
# `missing` lists what the issue asked for and no exact number was found for,
# and why: a curve read off a figure is not a quotation.

sources:
  - id: curl_state_sac
    label: "CURL, State SAC"
    citation: >-
      Laskin, Srinivas and Abbeel, "CURL: Contrastive Unsupervised
      Representations for Reinforcement Learning", ICML 2020
      (arXiv:2004.04136), Table 1, column "STATE SAC" of the "500K STEP
      SCORES" and "100K STEP SCORES" blocks.
    protocol: >-
      SAC from the true state (an upper bound for the pixel methods), scored
      at 100k and 500k environment steps (§5.1: "we measure the data-efficiency
      and performance ... at 100k and 500k environment steps"); mean ± std as
      printed. The caption gives 10 seeds for CURL's own column; the seeds,
      action repeat and evaluation episodes of the State SAC column are not
      stated. Ours: action repeat 1, 10 evaluation episodes on fixed seeds.
    points:
      - {task: cartpole_swingup, algorithm: sac, step: 100000, mean: 835, std: 22}
      - {task: reacher_easy, algorithm: sac, step: 100000, mean: 746, std: 25}
      - {task: ball_in_cup_catch, algorithm: sac, step: 100000, mean: 746, std: 91}
      - {task: cartpole_swingup, algorithm: sac, step: 500000, mean: 848, std: 15}
      - {task: reacher_easy, algorithm: sac, step: 500000, mean: 923, std: 24}
      - {task: ball_in_cup_catch, algorithm: sac, step: 500000, mean: 974, std: 33}
  - id: td3_table1
    label: "TD3 paper, Table 1"
    citation: >-
      Fujimoto, van Hoof and Meger, "Addressing Function Approximation Error
      in Actor-Critic Methods", ICML 2018 (arXiv:1802.09477v3), Table 1,
      row HalfCheetah, columns TD3 and SAC.
    protocol: >-
      "Max Average Return over 10 trials of 1 million time steps"; ± is one
      standard deviation over trials (printed for TD3 only). Gym
      HalfCheetah-v1 (mujoco-py); ours is gymnasium's HalfCheetah-v5 on
      MuJoCo 3. A maximum over the curve, at ten times our short budget.
    points:
      - {task: half_cheetah, algorithm: td3, step: 1000000, mean: 9636.95, std: 859.065}
      - {task: half_cheetah, algorithm: sac, step: 1000000, mean: 2347.19}

missing:
  - task: walker_run
    algorithm: sac
    note: >-
      CURL's and DrQ's tables report walker-walk, not walker-run; no table
      with state-based SAC on walker-run was found in the stored sources.
  - task: cartpole_swingup
    algorithm: d4pg
    note: >-
      D4PG's paper (Barth-Maron et al., ICLR 2018) and Acme (Hoffman et al.,
      2020) show DMControl results as curves only; no number to quote.
  - task: reacher_easy
    algorithm: d4pg
    note: >-
      D4PG's paper and Acme show DMControl results as curves only; no
      number to quote.
