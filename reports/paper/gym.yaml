# The Grad-CAPS paper's OpenAI Gym numbers (SAC), as printed: average reward
# (gym_reward) and action fluctuation in units of 10^-2 (gym_fluctuation).
# Car Racing: one map, no spread given (the paper prints single numbers).
source: "Grad-CAPS (IROS 2024), Table V (OpenAI Gym)"
values:
  - {table: gym_reward, task: half_cheetah, algorithm: sac, regulariser: vanilla, mean: 13060, std: 123}
  - {table: gym_reward, task: humanoid, algorithm: sac, regulariser: vanilla, mean: 7530, std: 428}
  - {table: gym_reward, task: car_racing, algorithm: sac, regulariser: vanilla, mean: 917}
  - {table: gym_reward, task: half_cheetah, algorithm: sac, regulariser: caps, mean: 10126, std: 15}
  - {table: gym_reward, task: humanoid, algorithm: sac, regulariser: caps, mean: 7076, std: 212}
  - {table: gym_reward, task: car_racing, algorithm: sac, regulariser: caps, mean: 932}
  - {table: gym_reward, task: half_cheetah, algorithm: sac, regulariser: grad_caps, mean: 13092, std: 97, bold: true}
  - {table: gym_reward, task: humanoid, algorithm: sac, regulariser: grad_caps, mean: 8014, std: 390, bold: true}
  - {table: gym_reward, task: car_racing, algorithm: sac, regulariser: grad_caps, mean: 942, bold: true}
  - {table: gym_fluctuation, task: half_cheetah, algorithm: sac, regulariser: vanilla, mean: 6.76, std: 0.02}
  - {table: gym_fluctuation, task: humanoid, algorithm: sac, regulariser: vanilla, mean: 1.13, std: 0.02}
  - {table: gym_fluctuation, task: car_racing, algorithm: sac, regulariser: vanilla, mean: 0.35}
  - {table: gym_fluctuation, task: half_cheetah, algorithm: sac, regulariser: caps, mean: 4.11, std: 0.02, bold: true}
  - {table: gym_fluctuation, task: humanoid, algorithm: sac, regulariser: caps, mean: 0.69, std: 0.02, bold: true}
  - {table: gym_fluctuation, task: car_racing, algorithm: sac, regulariser: caps, mean: 0.15}
  - {table: gym_fluctuation, task: half_cheetah, algorithm: sac, regulariser: grad_caps, mean: 6.08, std: 0.02}
  - {table: gym_fluctuation, task: humanoid, algorithm: sac, regulariser: grad_caps, mean: 0.75, std: 0.01}
  - {table: gym_fluctuation, task: car_racing, algorithm: sac, regulariser: grad_caps, mean: 0.08, bold: true}
