# Agent settings of the full-scale HalfCheetahXi-v0 bench (`benchmarks/paper_results.sh
# cheetah-full`, for a bigger machine or a Ray cluster): the paper's MVC (Appendix C, k growing
# by 1 every 150k steps up to 10, k = 10 on transfer) and SB3 baselines at the RL Zoo's
# HalfCheetah settings where the Zoo has them.
mvc:
  preset: paper
sb3:TD3:
  learning_starts: 10000
  action_noise: {type: normal, sigma: 0.1}
sb3:DDPG:
  learning_starts: 10000
  action_noise: {type: normal, sigma: 0.1}
sb3:SAC:
  learning_starts: 10000
sb3-contrib:TRPO:
  n_steps: 1000
  batch_size: 100
