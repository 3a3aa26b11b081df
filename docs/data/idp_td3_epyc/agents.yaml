# Agent settings of the InvertedDoublePendulumXi-v0 bench at 30000 source steps (docs/RESULTS.md,
# "Training from scratch" and "Transfer"): MVC with its task preset, `inverteddoublependulum` (what
# it changes, and why, is in mvc_agent/presets/inverteddoublependulum.yaml). SB3 defaults
# except, as on the other tasks: learning_starts 1000 for the off-policy agents, Gaussian action
# noise 0.1 for TD3 and DDPG (SB3's default is none), rollouts of 1000 steps for TRPO and PPO
# (the budgets are multiples of it).
mvc:
  preset: inverteddoublependulum
  noise_decay_steps: 8000  # the preset's decay when this bench ran (it now has 10^6)
sb3:TD3: &offpolicy
  learning_starts: 1000
  action_noise: {type: normal, sigma: 0.1}
sb3:DDPG: *offpolicy
sb3:SAC:
  learning_starts: 1000
sb3-contrib:TRPO: &onpolicy
  n_steps: 1000
  batch_size: 100
sb3:PPO: *onpolicy
