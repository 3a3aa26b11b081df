# Short runs on PendulumXi-v0 (thousands of steps instead of the paper's hundreds of thousands).
# Same networks, model learning rates, planner and model schedule as the paper; what changes:
# - value_td: replay. TD on replay minibatches of 256 instead of the current transition only;
#   Eq. 5 alone had not learned Pendulum after 20k steps; with replay TD the Table 3 bench ends
#   at -120.4 +- 34.6 at 8k steps on 3 seeds (docs/RESULTS.md "Training from scratch").
# - value_lr 1e-3 (paper 1e-4) and tau 0.005 (default 0.001): at 1e-4 the value of the states
#   where full torque holds the pendulum still was not learnt by 8k steps, and the greedy policy
#   stayed there from 2 of 10 evaluation starts (mean -432, a first-round run whose data was
#   not kept); at 1e-3 seed 0 was at -205.5 by 4k steps (docs/RESULTS.md "Learning from scratch").
# - the noise decays over 8k steps instead of 1M.
# k stays 0 from scratch (k_increase_every is far beyond the run): with a 1-D action, 200
# random starts already cover the action range; transfer still uses k = 10.
base: paper
value_td: replay
value_batch_size: 256
value_lr: 0.001
tau: 0.005
noise_decay_steps: 8000
buffer_size: 100000
