# ReacherXi-v0 and its variants, runs of 10^4 steps (`mvc train --env ReacherXi-v0` picks it). It
# starts from `invertedpendulum` (normalise, models trained every step, 1000 random warm-up
# steps, k = 0 from scratch, transfer_k 3) and changes the value update to the pendulum's:
# - value_td: cvi, value_batch_size: 64, cvi_actions: 8. f_V(s) is fit to the model's backup,
#   max over the stored action and 8 uniform ones of f_R(s, a) + gamma f_V'(s + f_T(s, a)), on
#   replay states, where replay TD fits the value of the noisy policies that filled the buffer.
#   The reward pays for the fingertip's distance and a^2; over one step an action only changes
#   velocities, so the planner is exactly as good as f_V's ranking of next states. With replay
#   TD, f_V valued the greedy policy's states at a mean return of -16.2 where it got -10.5,
#   and the greedy policy stopped short of the target: -13.0 at 10000 steps (seed 0, 10
#   episodes), 6.5 below SB3's TD3. With the backup: -6.4 (TD3 -6.5), model and planner alike.
# - value_lr: 1e-3, noise_decay_steps: 8000 and value_n_step: 1 kept: `invertedpendulum` had
#   them when these runs were made; its 3e-4, its noise decay over 10^6 steps and its 10-step
#   targets have not been measured on this task (n-step targets are replay TD's, not cvi's).
# Measured: benchmarks/learning_check.py --env ReacherXi-v0 --config reacher, docs/RESULTS.md
# "ReacherXi-v0" (3 seeds beside SB3's TD3 and SAC).
base: invertedpendulum
value_td: cvi
value_batch_size: 64
cvi_actions: 8
value_lr: 0.001
noise_decay_steps: 8000
value_n_step: 1
