# Agent settings of the ReacherXi-v0 bench at 10000 source steps (docs/RESULTS.md,
# "Training from scratch" and "Transfer"): MVC with its task preset, `reacher` (what it
# changes, and why, is in mvc_agent/presets/reacher.yaml). SB3 defaults except:
# learning_starts 1000 for the off-policy agents, Gaussian action noise 0.1 for TD3 and DDPG
# (SB3's default is none), rollouts of 1000 steps for TRPO and PPO (the budgets are multiples
# of it).
mvc:
  preset: reacher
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
