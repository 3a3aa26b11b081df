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
