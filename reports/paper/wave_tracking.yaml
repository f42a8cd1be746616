# The Grad-CAPS paper's numbers for trajectory tracking (§IV, table
# "Results of trajectory tracking": (a) average reward, (b) action fluctuation).
# Printed as in the paper; "Baseline" there is Vanilla SAC.
source: "Grad-CAPS (IROS 2024), Table II (trajectory tracking)"
values:
  - {table: wave_reward, task: wave_square, algorithm: sac, regulariser: vanilla, mean: -14.3, std: 0.6}
  - {table: wave_reward, task: wave_square, algorithm: sac, regulariser: caps, mean: -18.6, std: 0.7}
  - {table: wave_reward, task: wave_square, algorithm: sac, regulariser: grad_caps, mean: -14.3, std: 0.5, bold: true}
  - {table: wave_reward, task: wave_cosine, algorithm: sac, regulariser: vanilla, mean: -16.6, std: 2.6}
  - {table: wave_reward, task: wave_cosine, algorithm: sac, regulariser: caps, mean: -20.7, std: 2.5}
  - {table: wave_reward, task: wave_cosine, algorithm: sac, regulariser: grad_caps, mean: -14.2, std: 1.8, bold: true}
  - {table: wave_fluctuation, task: wave_square, algorithm: sac, regulariser: vanilla, mean: 0.15, std: 0.4}
  - {table: wave_fluctuation, task: wave_square, algorithm: sac, regulariser: caps, mean: 0.14, std: 0.2, bold: true}
  - {table: wave_fluctuation, task: wave_square, algorithm: sac, regulariser: grad_caps, mean: 0.14, std: 0.4}
  - {table: wave_fluctuation, task: wave_cosine, algorithm: sac, regulariser: vanilla, mean: 0.29, std: 0.19}
  - {table: wave_fluctuation, task: wave_cosine, algorithm: sac, regulariser: caps, mean: 0.09, std: 0.03, bold: true}
  - {table: wave_fluctuation, task: wave_cosine, algorithm: sac, regulariser: grad_caps, mean: 0.17, std: 0.12}
