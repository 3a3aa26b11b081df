# PendulumXi-v0 and its variants (`mvc train PendulumXi-v0` picks it; `mvc demo` keeps
# `pendulum-short`, faster at its 6000 steps, where this preset was no better):
# `pendulum-short` with 4 value updates per env step instead of 2.
# The diagnosis puts the pendulum's failures in the value, not in the model (f_T nRMSE 0.008) or
# the planner (regret 0.01 of the spread): from some starts the greedy policy holds the rod near
# the bottom at full torque. At 10000 steps, 10 evaluation episodes (benchmarks/learning_check.py
# --config pendulum-short --seeds 10), `pendulum-short` ended >= -200 on 3 of 10 seeds (mean
# -297.4; seed 1 -578.1). With value_updates_per_step 4, seed 1 ended at -191.6; the 10 seeds
# are in docs/RESULTS.md, "Making MVC learn". Tried and not kept on seed 1: discount 0.98
# (-553.2); normalise + 1000 random warm-up steps (-313.2, and -211.4 on seed 0).
# Training is about 1.5x slower per step (the value updates dominate a step at k = 0).
base: pendulum-short
value_updates_per_step: 4
