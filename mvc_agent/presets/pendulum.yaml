# PendulumXi-v0 and its variants (`mvc train PendulumXi-v0` picks it): the `pendulum-short`
# preset unchanged. At 10000 steps, 10 evaluation episodes (benchmarks/learning_check.py
# --config pendulum-short --seeds 10), it ends >= -200 on 3 of 10 seeds (mean -297.4, worst
# -578.1). The diagnosis puts the failures in the value, not in the model (f_T nRMSE 0.008) or the
# planner (regret 0.01 of the spread). Levers measured on top of it and not kept
# (docs/RESULTS.md, "Making MVC learn"):
# - value_updates_per_step 4: seeds 1-7 -191.6, -207.0, -196.1, -262.2, -433.7, -230.1, -454.5
#   (mean -282.2, against -290.0 for the same seeds without it; 2 of 7 >= -200 either way),
#   and 1.5-2x slower;
# - discount 0.98: seed 1 -553.2 (-578.1 without);
# - normalise + 1000 random warm-up steps: -211.4 and -313.2 (seeds 0-1); the same with models
#   trained every step, -188.6 (seed 0; 3x slower).
base: pendulum-short
