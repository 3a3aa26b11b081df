# Agent settings of the reduced HalfCheetahXi-v0 -> Harder bench (docs/RESULTS.md, "The bigger task").
# MVC: the `halfcheetah` preset (mvc_agent/presets/halfcheetah.yaml: normalised networks, models
# trained every step, 1000 random warm-up steps, k = 3 from scratch and on the target).
# TD3: SB3 defaults, learning_starts 1000, Gaussian action noise 0.1 (as the RL Zoo's
# HalfCheetah setting, whose learning_starts of 10000 is half this budget).
mvc:
  preset: halfcheetah
  noise_decay_steps: 20000  # the preset's decay when this bench ran (it now has 10^6)
sb3:TD3:
  learning_starts: 1000
  action_noise: {type: normal, sigma: 0.1}
