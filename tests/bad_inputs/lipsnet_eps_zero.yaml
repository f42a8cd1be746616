# Bad input: LipsNet with ε = 0, where a state whose Jacobian vanishes divides by zero.
# expect: lipsnet.eps | ε is 0: it must be positive
experiment: bad
defaults:
  steps: 100
  learning_starts: 50
  buffer_size: 1000
  eval_every: 50
  eval_episodes: 2
  device: cpu
  sac:
    hidden: [8, 8]
    batch_size: 16
  lipsnet:
    eps: 0.0  # <- the error's line
  tasks:
    wave:
      amplitude: 1.0
      period: 100
      episode_length: 200
      action_bound: 1.5
groups:
  main:
    tasks: [wave_cosine]
    algorithms: [sac]
    regularisers: [vanilla, lipsnet]
    seeds: [0]
