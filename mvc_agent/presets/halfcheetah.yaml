# HalfCheetahXi-v0 and its variants, runs of 10^4 to 10^5 steps (`mvc train --env HalfCheetahXi-v0`
# picks it). It starts from `pendulum-short` (replay TD, value lr 1e-3, tau 0.005) and changes:
# - normalise: true. The 17 state dimensions span two orders of magnitude (joint angles ~0.1,
#   velocities ~10); standardised inputs and targets let f_T learn every dimension's change.
# - model_train_every: 1, model_updates: 1 (paper: 2 updates every 40 steps, a schedule for runs
#   of millions of steps). 20x the model updates per env step; training runs ~3x slower.
# - random_steps: 1000. The first 1000 actions are uniform, so the models first see the whole
#   action box rather than an untrained planner's few corners.
# - k_initial: 3 (paper: 0, +1 every 150k steps). With a 6-D action, 200 random starts cover the
#   box sparsely; three Adam steps refine them. transfer_k: 3 keeps the planner as trained.
# - noise_decay_steps: 1000000, the `paper` preset's (the paper gives no length; docs/RESULTS.md
#   "HalfCheetahXi-v0"): the OU noise stays near full strength over these runs. At 50k steps on
#   seeds 0-2: 1535.5, 1004.6, 1035.6 (AMD EPYC) against 1840.4, 509.4, 807.9 with the
#   20000-step decay this preset had before (Intel Xeon with AMX; P = 0.67 across the two CPUs).
#   It trades seed 0's best run for seed 1's slow gait (509.4), which the longer noise leaves.
#   P(MVC > TD3) = 0.67 [0.11, 1.00] against TD3 on the same CPU (1025.7, 1171.4, 997.7; mean
#   1191.9 against 1064.9), 0.89 [0.56, 1.00] against TD3 on the AMX machine (956.8, 1035.5,
#   609.3), where the 20000-step decay (also on the AMX machine) gave 0.44 [0.00, 1.00]. At 10k on seeds 0-3: 1221.6,
#   1000.3, 780.9, 446.5 (all on the AMD EPYC) against 1349.9, 291.0, 408.9, 530.4 (seeds 0-2 on
#   the AMX machine, seed 3 on the AMD EPYC beside its 446.5). The CPU alone can move a run, as
#   on InvertedDoublePendulum (docs/RESULTS.md). Every run before this change had 20000
#   (`--set noise_decay_steps=20000` repeats them).
# Measured (docs/RESULTS.md "HalfCheetahXi-v0"): pendulum-short alone (noise_decay_steps 20000)
# -43.6 at 20k steps (the `cheetah` bench of commit 89f0dde); then benchmarks/learning_check.py,
# seed 0, 2 evaluation episodes: with the model schedule, random warm-up and normalise (k = 0)
# 809.4 at 10k; + k = 3 1406.2 at 7.5k, 1875.3 at 10k. The shares of normalise and of the model
# schedule were not separated.
base: pendulum-short
normalise: true
model_train_every: 1
model_updates: 1
random_steps: 1000
k_initial: 3
transfer_k: 3
noise_decay_steps: 1000000
