# InvertedPendulumXi-v0 and its variants (`mvc train --env InvertedPendulumXi-v0` picks it): the
# `halfcheetah` levers at k = 0, and a slower value fit to 10-step targets. It starts from `pendulum-short` and changes:
# - random_steps: 1000. With `pendulum-short` seed 1 pushed at full force from the first step and
#   never left the bound (every evaluation 2 steps long); uniform warm-up actions show the models
#   both directions of force.
# - normalise: true, model_train_every: 1, model_updates: 1 (as `halfcheetah`).
# - transfer_k: 3; from scratch k stays 0: with a 1-D action 200 random starts cover the range.
# - noise_decay_steps: 1000000, the paper's (`pendulum-short`: 8000). The OU noise stays at
#   0.99-1.0 of its scale over a run of 10^4 steps instead of falling to 0.1 by step 8000. Once
#   the pole is balanced, a noiseless policy fills the buffer with upright stretches and no falls,
#   and the value fit to that buffer flattens across the states one push reaches; with the noise
#   kept, states near the edge and their falls keep coming (as TD3 and DDPG keep their Gaussian
#   noise 0.1 in the benches). At 10000 steps on seeds 0-9 (chosen on 2, 6, 7, 8, the 8000-step
#   decay's failures, then run on the others): 1000.0, 1000.0, 910.1, 1000.0, 1000.0, 1000.0,
#   242.7, 1000.0, 1000.0, 1000.0 (8 of 10 at 1000, mean 915.3), against 1000.0, 1000.0, 641.8,
#   1000.0, 1000.0, 1000.0, 103.6, 296.7, 346.4, 1000.0 with the 8000-step decay (6 of 10, mean
#   738.9): as high or higher on every seed, P = 0.61 [0.40, 0.80]. Seeds 10 and 11, run at both
#   after the choice: 368.5 and 1000.0 against 74.2 and 1000.0.
# - value_lr: 3e-4 (`pendulum-short`: 1e-3). The pole falls when f_V, flat across the states one
#   push reaches, lets its small errors pick the push, and the pushes swing from bound to bound
#   in a growing oscillation (benchmarks/diagnose.py). A value that learns 3.3x slower loses
#   the balance less often; it still does on some seeds.
# - value_n_step: 10 (replay TD targets of 10 steps of reward before f_V' bootstraps; the paper's
#   Eq. 5 is 1 step). Each failure above is a value that does not tell the states that stay up
#   from those that fall within ~50 steps; a 1-step target carries a fall back one step per
#   update, 10 steps carry it 10 times as far; both fit the value of the buffer's behaviour. Measured on an AMD EPYC (Zen 3, AVX2; the preset before it ran on the
#   same CPU, seeds 0-7), at 5000 / 10000 steps: 1000.0 / 1000.0, 1000.0 / 1000.0,
#   1000.0 / 1000.0, 1000.0 / 861.5, 1000.0 / 1000.0, 281.8 / 1000.0, 141.7 / 918.9,
#   1000.0 / 1000.0 (6 of 8 at 1000 by 5000 steps, mean 972.5 at 10000, lowest 861.5), against
#   the 1-step targets' 73.2 / 1000.0, 76.0 / 1000.0, 90.3 / 1000.0, 159.9 / 1000.0,
#   50.3 / 148.6, 834.8 / 1000.0, 59.4 / 141.3, 60.2 / 1000.0 (none at 1000 by 5000 steps, mean
#   786.2, lowest 141.3). P(10 > 1) = 0.95 [0.83, 1.00] at 5000 steps, 0.53 [0.31, 0.75] at
#   10000 (six seeds tie at 1000). Seeds 8 and 9 after the choice: 1000.0 / 1000.0 and
#   179.1 / 909.0. 5 steps, on seeds 0, 4, 6: 1000.0 / 151.9, 910.4 / 719.7,
#   904.0 / 1000.0.
# Measured with the 8000-step noise decay and 1-step targets (benchmarks/learning_check.py --env
# InvertedPendulumXi-v0 --config invertedpendulum --set noise_decay_steps=8000 --set
# value_n_step=1 [--set value_lr=0.001] --steps 10000 --every 2500 --seeds 1 --first-seed N
# --target 1000, 10 evaluation episodes; docs/RESULTS.md "InvertedPendulumXi-v0"), at 10000 steps
# on seeds 0-7 (chosen on seeds 0-5), on the AMX machine unless named:
# - value_lr 3e-4: 1000.0, 1000.0, 641.8, 1000.0, 1000.0, 1000.0, 103.6, 296.7 (5 of 8 at 1000);
# - value_lr 1e-3: 617.0, 623.2, 170.5, 654.2, 79.1, 1000.0, 255.3, 128.9 (1 of 8).
#   P(3e-4 > 1e-3) = 0.76 [0.50, 0.97]. Neither holds the balance on every seed.
# - seeds 8 and 9, the preset alone: 346.4 and 1000.0 (6 of 10 at 1000 over seeds 0-9).
# - value_lr 1e-4 (the paper's): 240.5 on seed 2, still climbing: too slow for 10000 steps.
# Not taken: value_lr 3e-4 with tau 1e-3 (the paper's tau; `pendulum-short`: 5e-3) ended at
# 92.2 on seed 2. The `pendulum` preset's value_td cvi (with value_batch_size 64, cvi_actions 8)
# ended at 130.0 and 78.8 (seeds 0 and 2; seed 2 was at 1000.0 at 5000 steps).
# Not taken: planner_action_cost 0.1 (a tie-breaker toward gentle pushes) ended at 751.1,
# 102.8, 1000.0, 1000.0, 171.2, 149.5, 495.0, 1000.0 on seeds 0, 1, 2, 3, 4, 6, 7, 8 (the
# preset: 1000.0, 1000.0, 641.8, 1000.0, 1000.0, 103.6, 296.7, 346.4), P = 0.42 [0.16, 0.69];
# 1.0 ended at 242.1 on seed 2.
# Not taken: planner_horizon 3 (sequences of 3 actions through the model, k = 0) ended at
# 1000.0, 1000.0, 1000.0, 748.6, 88.5, 857.7, 333.1, 1000.0, 188.0 on seeds 0-8 (the preset:
# 1000.0, 1000.0, 641.8, 1000.0, 1000.0, 1000.0, 103.6, 296.7, 346.4), P = 0.46 [0.21, 0.72];
# horizon 5 ended at 900.6 on seed 2.
# Not taken: noise_dt 1 (OU noise at full strength within a few steps of a reset and mixing
# over ~7 steps, where dt 0.01 starts each episode near 0 and drifts over ~667) ended at 732.6
# and 1000.0 on seeds 2 and 6 (the preset then, 1-step targets on the AMX machine: 910.1 and 242.7); both learnt faster (807.1 and
# 523.1 at 5000 steps, against 293.1 and 51.3), but seed 2 ended lower.
# Not taken: termination_cost 100 (c off the reward of each fall in the value's target; AMD EPYC) ended at
# 1000.0, 1000.0, 431.9, 1000.0, 1000.0, 1000.0, 1000.0 on seeds 0, 1, 2, 3, 4, 6, 9 (the
# preset: 1000.0, 1000.0, 1000.0, 861.5, 1000.0, 918.9, 909.0), P = 0.61 [0.37, 0.86], and was
# below 170 at 5000 steps on six of them.
base: pendulum-short
normalise: true
model_train_every: 1
model_updates: 1
random_steps: 1000
transfer_k: 3
value_lr: 0.0003
noise_decay_steps: 1000000
value_n_step: 10
