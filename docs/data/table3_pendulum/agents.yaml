# Agent settings of the PendulumXi-v0 bench (docs/RESULTS.md, "Training from scratch" and "Transfer").
# TD3 and DDPG: the RL Zoo's Pendulum settings. SAC: lr 1e-3, learning_starts 1000.
# TRPO and PPO: rollouts of 1000 steps (the budgets are multiples of it), gamma 0.9 as in the Zoo.
mvc:
  preset: pendulum-short
sb3:TD3: &zoo_pendulum
  learning_rate: 0.001
  gamma: 0.98
  buffer_size: 200000
  learning_starts: 1000
  action_noise: {type: normal, sigma: 0.1}
  policy_kwargs: {net_arch: [400, 300]}
sb3:DDPG: *zoo_pendulum
sb3:SAC:
  learning_rate: 0.001
  learning_starts: 1000
sb3-contrib:TRPO: &onpolicy_pendulum
  learning_rate: 0.001
  n_steps: 1000
  batch_size: 100
  gamma: 0.9
  gae_lambda: 0.95
sb3:PPO: *onpolicy_pendulum
