# The Grad-CAPS paper's claims as checkable statements about its tables.
# `bench-suite report` checks each against the paper's own numbers
# (reports/paper/*.yaml) and against ours, and prints the audit at the top
# of reports/README.md. Every claim sentence of §IV, in the paper's order,
# with its words. Kinds: best, worst (a regulariser in every column of every
# algorithm), better (one regulariser than another), comparable (not worse
# than another by more than the larger spread: the printed one on the
# paper's numbers, over seeds on ours), algorithm_better (one algorithm than the others, row by
# row), less_sensitive_to_lambda (the spread of means over λ_T), and
# lower_lambda_better / lower_lambda_worse (the smallest λ_T against the
# largest). `quantifier: most` for the paper's "generally" (more than half
# of the cells), else every cell. `regularised_group` checks a claim under
# another form of the loss: CAPS's and Grad-CAPS's cells from that group,
# Vanilla's from the table's. Words in [brackets] are ours: what the
# sentence is checked as.
claims:
  # §IV-B Trajectory tracking (Table II, Fig. "λ_T ablation").
  - section: "§IV-B"
    sentence: "From the table, Grad-CAPS clearly outperforms the other two in terms of average rewards."
    table: wave_reward
    kind: best
    regulariser: grad_caps
  - section: "§IV-B"
    sentence: "We observe that excessive regularization of action differences in the CAPS agent leads to a significant loss in policy expressiveness in both tests [lowest reward] …"
    table: wave_reward
    kind: worst
    regulariser: caps
  - section: "§IV-B"
    sentence: "… though the agent has the least action fluctuation."
    table: wave_fluctuation
    kind: best
    regulariser: caps
  - section: "§IV-B"
    sentence: "The baseline agent performs well in the square wave tracking task [its reward comparable to Grad-CAPS's] …"
    table: wave_reward
    tasks: [wave_square]
    kind: comparable
    regulariser: vanilla
    than: grad_caps
  - section: "§IV-B"
    sentence: "… however, in the cosine wave tracking task, the lack of smoothness regularization results in a zigzagging trajectory when following the designed trajectory [Vanilla fluctuates more than Grad-CAPS]."
    table: wave_fluctuation
    tasks: [wave_cosine]
    kind: better
    regulariser: grad_caps
    than: vanilla
  - section: "§IV-B"
    sentence: "In contrast, our regularization method outperforms other methods [best reward] …"
    table: wave_reward
    kind: best
    regulariser: grad_caps
  - section: "§IV-B"
    sentence: "… while effectively reducing zigzagging in actions and enabling the agent to stabilize action changes [fluctuation below Vanilla's]."
    table: wave_fluctuation
    kind: better
    regulariser: grad_caps
    than: vanilla
  - section: "§IV-B"
    sentence: "Grad-CAPS performs well by following the reference path while maintaining a reasonably smooth trajectory [fluctuation below Vanilla's]."
    table: wave_fluctuation
    kind: better
    regulariser: grad_caps
    than: vanilla
  - section: "§IV-B"
    sentence: "The performance of our Grad-CAPS agent in wave tracking remains consistent regardless of different weights … it is sensitive for the CAPS agent to choose a temporal weight for the performance [reward spread over λ_T]."
    table: wave_lambda_reward
    kind: less_sensitive_to_lambda
    regulariser: grad_caps
    than: caps
  - section: "§IV-B"
    sentence: "The CAPS agent performs better as weights become lower [reward at the smallest λ_T above that at the largest] …"
    table: wave_lambda_reward
    kind: lower_lambda_better
    regulariser: caps
  - section: "§IV-B"
    sentence: "… but it produces more zigzagging patterns at the same time [fluctuation at the smallest λ_T above that at the largest]."
    table: wave_lambda_fluctuation
    kind: lower_lambda_worse
    regulariser: caps
  - section: "§IV-B"
    sentence: "On the other hand, higher weights result in a loss of expressiveness for the CAPS agent [reward at the largest λ_T below that at the smallest]."
    table: wave_lambda_reward
    kind: lower_lambda_better
    regulariser: caps
  # §IV-C DMControl (Tables III and IV).
  - section: "§IV-C"
    sentence: "The findings indicate that adding the smoothness term Grad-CAPS generally outperforms other configurations (Vanilla and CAPS) in terms of average rewards …"
    table: dmc_reward
    kind: best
    quantifier: most
    regulariser: grad_caps
  - section: "§IV-C"
    sentence: "… and smoothness values across different algorithms and tasks."
    table: dmc_fluctuation
    kind: best
    quantifier: most
    regulariser: grad_caps
  - section: "§IV-C"
    sentence: "We also observe that the SAC agent has a better smoothness value compared to TD3, DDPG, and D4PG."
    table: dmc_fluctuation
    kind: algorithm_better
    algorithm: sac
  - section: "§IV-C"
    sentence: "Grad-CAPS consistently demonstrates improved outcomes when combined with various reinforcement learning algorithms and tasks [best reward in every cell] …"
    table: dmc_reward
    kind: best
    regulariser: grad_caps
  - section: "§IV-C"
    sentence: "… while maintaining comparable smoothness behaviors [fluctuation comparable to CAPS's]."
    table: dmc_fluctuation
    kind: comparable
    regulariser: grad_caps
    than: caps
  # §IV-D OpenAI Gym (Table V).
  - section: "§IV-D"
    sentence: "We observe that CAPS significantly emphasizes smoothness, resulting in the lowest smoothness scores in Half-Cheetah and Humanoid."
    table: gym_fluctuation
    tasks: [half_cheetah, humanoid]
    kind: best
    regulariser: caps
  - section: "§IV-D"
    sentence: "However, focusing on smoothness reduces its ability to adapt to tasks requiring action changes, reducing overall performance in task completion compared to other methods [CAPS lowest reward]."
    table: gym_reward
    kind: worst
    regulariser: caps
  - section: "§IV-D"
    sentence: "In contrast, our Grad-CAPS agent still balances between performance and expressive action, therefore outperforming in all tasks …"
    table: gym_reward
    kind: best
    regulariser: grad_caps
  - section: "§IV-D"
    sentence: "… while maintaining comparable smooth trajectories to CAPS."
    table: gym_fluctuation
    kind: comparable
    regulariser: grad_caps
    than: caps
  - section: "§IV-D"
    sentence: "Additionally, in Car-Racing, where achieving smoother actions is crucial for enhancing performance, our Grad-CAPS agent distinctly demonstrates better trajectory smoothness [lowest fluctuation]."
    table: gym_fluctuation
    tasks: [car_racing]
    kind: best
    regulariser: grad_caps
  - section: "§IV-C (SAC rows)"
    sentence: "Grad-CAPS generally outperforms Vanilla and CAPS in average reward [SAC rows]."
    table: dmc_forms_reward
    kind: best
    regulariser: grad_caps
  - section: "§IV-C (SAC rows)"
    sentence: "… and smoothness values across different algorithms and tasks [SAC rows]."
    table: dmc_forms_fluctuation
    kind: best
    quantifier: most
    regulariser: grad_caps
  - section: "§IV-C (SAC rows)"
    sentence: "… while maintaining comparable smoothness behaviors [fluctuation comparable to CAPS's, SAC rows]."
    table: dmc_forms_fluctuation
    kind: comparable
    regulariser: grad_caps
    than: caps
  # The same claims under the squared forms (CAPS's code's `½‖Δ‖²`, the paper's
  # Grad-CAPS form squared; the loss-form experiment): CAPS's and Grad-CAPS's
  # cells from the squared group, Vanilla's from the table's.
  - section: "§IV-C (SAC rows, squared forms)"
    sentence: "Grad-CAPS generally outperforms Vanilla and CAPS in average reward [SAC rows, squared forms]."
    table: dmc_forms_reward
    regularised_group: forms_squared
    kind: best
    regulariser: grad_caps
  - section: "§IV-C (SAC rows, squared forms)"
    sentence: "… and smoothness values across different algorithms and tasks [SAC rows, squared forms]."
    table: dmc_forms_fluctuation
    regularised_group: forms_squared
    kind: best
    quantifier: most
    regulariser: grad_caps
  - section: "§IV-C (SAC rows, squared forms)"
    sentence: "… while maintaining comparable smoothness behaviors [fluctuation comparable to CAPS's, SAC rows, squared forms]."
    table: dmc_forms_fluctuation
    regularised_group: forms_squared
    kind: comparable
    regulariser: grad_caps
    than: caps
  # The walker-run cells at the grid's budget and at the field's (the walker500k profile): the
  # paper's walker column has Grad-CAPS best (561.1 against Vanilla's 559.1 and CAPS's 498.4).
  - section: "§IV-C (walker-run, 100k and 500k steps)"
    sentence: "Grad-CAPS generally outperforms other configurations (Vanilla and CAPS) in terms of average rewards [walker-run, SAC, 100k steps]."
    table: dmc_forms_reward
    tasks: [walker_run]
    kind: best
    regulariser: grad_caps
  - section: "§IV-C (walker-run, 100k and 500k steps)"
    sentence: "Grad-CAPS generally outperforms other configurations (Vanilla and CAPS) in terms of average rewards [walker-run, SAC, 100k steps, squared forms]."
    table: dmc_forms_reward
    tasks: [walker_run]
    regularised_group: forms_squared
    kind: best
    regulariser: grad_caps
  - section: "§IV-C (walker-run, 100k and 500k steps)"
    sentence: "Grad-CAPS generally outperforms other configurations (Vanilla and CAPS) in terms of average rewards [walker-run, SAC, 500k steps]."
    table: dmc_walker500k_reward
    tasks: [walker_run]
    kind: best
    regulariser: grad_caps
  - section: "§IV-C (walker-run, 100k and 500k steps)"
    sentence: "Grad-CAPS generally outperforms other configurations (Vanilla and CAPS) in terms of average rewards [walker-run, SAC, 500k steps, squared forms]."
    table: dmc_walker500k_reward
    tasks: [walker_run]
    regularised_group: walker500k_squared
    kind: best
    regulariser: grad_caps
  - section: "§IV-C (walker-run, 100k and 500k steps)"
    sentence: "… while maintaining comparable smoothness behaviors [fluctuation comparable to CAPS's, walker-run, SAC, 500k steps]."
    table: dmc_walker500k_fluctuation
    tasks: [walker_run]
    kind: comparable
    regulariser: grad_caps
    than: caps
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
  - section: "§IV-B (long profile)"
    sentence: "Grad-CAPS performs well by following the reference path while maintaining a reasonably smooth trajectory [fluctuation below Vanilla's, at 100k steps]."
    table: wave_100k_fluctuation
    kind: better
    regulariser: grad_caps
    than: vanilla
  # The wave claims at 100k steps under the squared forms (the loss-form experiment).
  - section: "§IV-B (long profile, squared forms)"
    sentence: "Grad-CAPS clearly outperforms the other two in terms of average rewards [at 100k steps, squared forms]."
    table: wave_100k_reward
    regularised_group: forms_squared_100k
    kind: best
    regulariser: grad_caps
  - section: "§IV-B (long profile, squared forms)"
    sentence: "… CAPS … loss in policy expressiveness in both tests [lowest reward, at 100k steps, squared forms] …"
    table: wave_100k_reward
    regularised_group: forms_squared_100k
    kind: worst
    regulariser: caps
  - section: "§IV-B (long profile, squared forms)"
    sentence: "… though the agent has the least action fluctuation [at 100k steps, squared forms]."
    table: wave_100k_fluctuation
    regularised_group: forms_squared_100k
    kind: best
    regulariser: caps
  - section: "§IV-B (long profile, squared forms)"
    sentence: "Grad-CAPS performs well … reasonably smooth trajectory [fluctuation below Vanilla's, at 100k steps, squared forms]."
    table: wave_100k_fluctuation
    regularised_group: forms_squared_100k
    kind: better
    regulariser: grad_caps
    than: vanilla
