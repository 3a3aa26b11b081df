# PendulumXi-v0 and its variants (`mvc train --env PendulumXi-v0` picks it): `pendulum-short` with the
# value learnt by the backup of Continuous Value Iteration (the paper's Eq. 1) through the learnt
# model, the models trained every step so that the backup reads an accurate model early, and
# model networks of 2 x 256 instead of the paper's 2 x 512.
# - value_td: cvi, value_batch_size: 64, cvi_actions: 8. The target of f_V at a replay state is
#   the best of f_R(s, a) + gamma * f_V'(s + f_T(s, a)) over the stored action and 8 random ones.
#   With `pendulum-short`'s replay TD (r + gamma * f_V'(s') on old transitions), f_V is the value
#   of the replay's mix of past policies; from some starts the greedy policy then held the rod
#   near the bottom at full torque, and 10000 steps ended >= -200 on 3 of 10 seeds (mean -297.4;
#   the diagnosis put the error in f_V, not in the model or the planner).
# - model_train_every: 1, model_updates: 1 (the paper trains 2 steps every 40). With the paper's
#   schedule the backup read a model trained 125 steps by 2500 env steps: -1478.9 and -1483.0 at
#   2500 steps and -968.9 and -1318.1 at 5000 (seeds 1 and 8; those two runs had
#   value_batch_size 256 and 16 CVI actions), worse than with replay TD.
# - transition_hidden, reward_hidden, termination_hidden: [256, 256]. The backup and the model's
#   training every step made 2 x 512 networks cost 3x the wall time of `pendulum-short`; 2 x 256
#   takes about 0.4x of that. With 2 x 512: 10 of 10 seeds >= -200 at 5000 steps, 9 of 10 at 10000
#   (seed 1 fell to -236.5). With 2 x 128 (about 0.3x): 9 of 10 at 10000, seed 4 at -235.8 (f_T's
#   error 4x that of 2 x 512; slower swing-ups from some starts). The value keeps the paper's sizes.
# - transfer_k: 0 (the paper's 10). Fine-tuning plans as the source was trained: with a 1-D action
#   the 200 random starts already cover the range, and a step at k = 10 took 2.1x one at k = 0
#   (33.9 against 16.4 steps/s, benchmarks/train_speed.py, 1 thread, idle; docs/RESULTS.md
#   "The demo and the CPU") without a better transfer (benchmarks/demo_seeds.py, 6000 + 2000
#   steps: fine-tuned minus zero-shot +204.4 and +208.9 at k = 0 on seeds 0 and 1; at k = 10
#   +132.9 and +117.0 with the bf16 planner, +251.8 and +49.9 in fp32: at k = 10 the demo depends
#   on the CPU's precision, at k = 0 it cannot). `--set transfer_k=10` restores the paper's k.
# Measured (benchmarks/learning_check.py --config pendulum --steps 10000 --every 2500, seeds 0-9,
# 10 evaluation episodes; docs/RESULTS.md "Making MVC learn"): >= -200 on all 10 seeds at 5000
# steps (-186.2 to -179.0) and at 10000 (-189.3 to -179.1, mean -182.4); seeds 1 and 4 were the
# ones the sizes were chosen on.
base: pendulum-short
value_td: cvi
value_batch_size: 64
cvi_actions: 8
model_train_every: 1
model_updates: 1
transition_hidden: [256, 256]
reward_hidden: [256, 256]
termination_hidden: [256, 256]
transfer_k: 0
