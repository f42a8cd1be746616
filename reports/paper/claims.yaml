# The Grad-CAPS paper's claims as checkable statements about its tables.
# `bench-suite report` checks each against the paper's own numbers
# (reports/paper/*.yaml) and against ours, and prints the audit at the top
# of reports/README.md. Kinds: best, worst (a regulariser in every column of
# every algorithm), better (one regulariser than another), and
# less_sensitive_to_lambda (the spread of means over λ_T).
claims:
  - section: "§IV-B"
    sentence: "From the table, Grad-CAPS clearly outperforms the other two in terms of average rewards."
    table: wave_reward
    kind: best
    regulariser: grad_caps
  - section: "§IV-B"
    sentence: "Excessive regularization of action differences in the CAPS agent leads to a significant loss in policy expressiveness in both tests [lowest reward] …"
    table: wave_reward
    kind: worst
    regulariser: caps
  - section: "§IV-B"
    sentence: "… though the agent has the least action fluctuation."
    table: wave_fluctuation
    kind: best
    regulariser: caps
  - section: "§IV-B"
    sentence: "In the cosine wave tracking task, the lack of smoothness regularization results in a zigzagging trajectory [Vanilla fluctuates more than Grad-CAPS]."
    table: wave_fluctuation
    tasks: [wave_cosine]
    kind: better
    regulariser: grad_caps
    than: vanilla
  - section: "§IV-B"
    sentence: "The performance of our Grad-CAPS agent in wave tracking remains consistent regardless of different weights … it is sensitive for the CAPS agent [reward spread over λ_T]."
    table: wave_lambda_reward
    kind: less_sensitive_to_lambda
    regulariser: grad_caps
    than: caps
  - section: "§IV-C"
    sentence: "Adding the smoothness term Grad-CAPS generally outperforms other configurations (Vanilla and CAPS) in terms of average rewards … across different algorithms and tasks."
    table: dmc_reward
    kind: best
    regulariser: grad_caps
  - section: "§IV-C"
    sentence: "… and smoothness values across different algorithms and tasks."
    table: dmc_fluctuation
    kind: best
    regulariser: grad_caps
  - section: "§IV-D"
    sentence: "CAPS significantly emphasizes smoothness, resulting in the lowest smoothness scores in Half-Cheetah and Humanoid."
    table: gym_fluctuation
    tasks: [half_cheetah, humanoid]
    kind: best
    regulariser: caps
  - section: "§IV-D"
    sentence: "Our Grad-CAPS agent … outperforming in all tasks."
    table: gym_reward
    kind: best
    regulariser: grad_caps
  - section: "§IV-C (short profile)"
    sentence: "Grad-CAPS generally outperforms Vanilla and CAPS in average reward [SAC rows at 100k steps]."
    table: dmc_short_reward
    kind: best
    regulariser: grad_caps
  # The wave claims once more at five times the budget (the long profile).
  - section: "§IV-B (long profile)"
    sentence: "Grad-CAPS clearly outperforms the other two in terms of average rewards [at 100k steps]."
    table: wave_100k_reward
    kind: best
    regulariser: grad_caps
  - section: "§IV-B (long profile)"
    sentence: "… CAPS … loss in policy expressiveness in both tests [lowest reward, at 100k steps] …"
    table: wave_100k_reward
    kind: worst
    regulariser: caps
  - section: "§IV-B (long profile)"
    sentence: "… though the agent has the least action fluctuation [at 100k steps]."
    table: wave_100k_fluctuation
    kind: best
    regulariser: caps
  - section: "§IV-B (long profile)"
    sentence: "In the cosine wave … zigzagging trajectory [Vanilla fluctuates more than Grad-CAPS, at 100k steps]."
    table: wave_100k_fluctuation
    tasks: [wave_cosine]
    kind: better
    regulariser: grad_caps
    than: vanilla
