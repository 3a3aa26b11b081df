# Agent settings of the reduced HalfCheetahXi-v0 -> Harder run (docs/RESULTS.md, "The bigger task").
# MVC: the short-run preset (replay TD, value lr 1e-3, tau 0.005) with the noise decayed over the
# 20k source steps. TD3: SB3 defaults, learning_starts 1000, Gaussian action noise 0.1 (as the
# RL Zoo's HalfCheetah setting, whose learning_starts of 10000 is half this budget).
mvc:
  preset: pendulum-short
  noise_decay_steps: 20000
sb3:TD3:
  learning_starts: 1000
  action_noise: {type: normal, sigma: 0.1}
