# InvertedPendulumXi-v0 and its variants (`mvc train InvertedPendulumXi-v0` picks it): the
# `halfcheetah` levers at k = 0. It starts from `pendulum-short` and changes:
# - random_steps: 1000. With `pendulum-short` seed 1 pushed at full force from the first step and
#   never left the bound (every evaluation 2 steps long); uniform warm-up actions show the models
#   both directions of force.
# - normalise: true, model_train_every: 1, model_updates: 1 (as `halfcheetah`).
# - transfer_k: 3; from scratch k stays 0: with a 1-D action 200 random starts cover the range.
# Measured (benchmarks/learning_check.py --env InvertedPendulumXi-v0 --steps 10000 --every 2500
# --seeds 3 --target 1000, 10 evaluation episodes; docs/RESULTS.md "Making MVC learn"): 617.0,
# 623.2 and 170.5 at 10000 steps (seeds 0-2). On the commit before f_D waited for the first
# fall (5c496a1) the same seeds gave 1000.0, 1000.0 and 949.3: a run's path turns on changes
# that small, and the pole is balanced by 10000 steps in about a third of the runs. The value,
# not the model or the planner, loses the balance (benchmarks/diagnose.py).
# Not taken: the `pendulum` preset's value_td cvi (with value_batch_size 64, cvi_actions 8)
# ended at 130.0 and 78.8 (seeds 0 and 2; seed 2 was at 1000.0 at 5000 steps).
base: pendulum-short
normalise: true
model_train_every: 1
model_updates: 1
random_steps: 1000
transfer_k: 3
