# The paper's hyper-parameters (Appendix C), as the MVCConfig defaults, with the few choices the
# paper leaves open, so a reader sees them in one place; every other field keeps its MVCConfig
# default, which changes nothing the paper specifies. Open in the paper and chosen here (each
# documented in MVCConfig): the discount, tau, OU theta and dt, and the noise's schedule. The
# paper says only that the noise "will be decayed with the progress of training"; 10^6 steps,
# the length of its longer runs, is this package's choice, and RESULTS calls it "the paper's
# decay" for short.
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
noise_theta: 0.15       # not in the paper (DDPG's)
noise_dt: 0.01          # not in the paper
noise_decay_steps: 1000000   # not in the paper, which decays the noise over training
noise_final_scale: 0.1  # not in the paper
