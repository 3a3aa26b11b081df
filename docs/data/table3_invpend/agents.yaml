# Agent settings of the InvertedPendulumXi-v0 bench (docs/RESULTS.md, "Training from scratch" and
# "Transfer"). SB3 defaults except: learning_starts 1000 for the off-policy agents (the budget is
# 6000 steps), Gaussian action noise 0.1 for TD3 and DDPG (SB3's default is none), rollouts of
# 1000 steps for TRPO and PPO (the budgets are multiples of it).
mvc:
  preset: pendulum-short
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
