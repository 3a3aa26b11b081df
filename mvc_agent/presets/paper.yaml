# The paper's hyper-parameters (Appendix C), as the MVCConfig defaults; stated here in full
# so a reader sees them in one place. Discount, tau, OU theta/dt and the noise decay are not
# given in the paper; the values below are the DDPG-style choices documented in MVCConfig.
gamma: 0.99
transition_hidden: [512, 512]
reward_hidden: [512, 512]
termination_hidden: [512, 512]
value_hidden: [256, 256, 128, 128]
model_lr: 0.001
value_lr: 0.0001
tau: 0.001
value_td: online          # Eq. 5: TD on the current transition only
value_updates_per_step: 2
model_train_every: 40
model_updates: 2
model_batch_size: 512
buffer_size: 1000000
planner_starts: 200
planner_lr: 0.1
k_initial: 0
k_increase_every: 150000
k_max: 10
transfer_k: 10
termination: auto
noise_sigma: 0.15
noise_decay_steps: 1000000
