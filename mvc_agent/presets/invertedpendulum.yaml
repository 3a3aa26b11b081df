# InvertedPendulumXi-v0 and its variants (`mvc train InvertedPendulumXi-v0` picks it): the
# `halfcheetah` levers at k = 0. It starts from `pendulum-short` and changes:
# - random_steps: 1000. With `pendulum-short` seed 1 pushed at full force from the first step and
#   never left the bound (every evaluation 2 steps long); uniform warm-up actions show the models
#   both directions of force.
# - normalise: true, model_train_every: 1, model_updates: 1 (as `halfcheetah`).
# - transfer_k: 3; from scratch k stays 0: with a 1-D action 200 random starts cover the range.
# Measured (benchmarks/learning_check.py --env InvertedPendulumXi-v0 --steps 10000 --every 2500
# --seeds 3 --target 1000, 10 evaluation episodes; docs/RESULTS.md "Making MVC learn"): 1000.0,
# 1000.0 and 949.3 at 10000 steps (seeds 0-2); seeds 0 and 1 first reached 1000 at 5000 and 7500.
# Not taken: the `pendulum` preset's value_td cvi (with value_batch_size 64, cvi_actions 8)
# ended at 130.0 and 78.8 (seeds 0 and 2; seed 2 was at 1000.0 at 5000 steps).
base: pendulum-short
normalise: true
model_train_every: 1
model_updates: 1
random_steps: 1000
transfer_k: 3
