# InvertedDoublePendulumXi-v0 and its variants (`mvc train --env InvertedDoublePendulumXi-v0` picks it):
# the `invertedpendulum` levers but its 10-step value targets. These are normalise, models trained
# every step, 1000 random warm-up steps, k = 0 from scratch, transfer_k 3, value_lr 3e-4 and the
# paper's noise decay over 10^6 steps; the value keeps 1-step targets (value_n_step: 1), which
# every run below had. The runs below that do not name the decay had the 8000-step decay of
# `pendulum-short` (`--set noise_decay_steps=8000` repeats them). The paper's decay gave 527.7,
# 9339.4 and 9351.3 at 30000 steps on seeds 0-2 on the AMX machine, against 4869.2, 9332.2 and
# 8444.8 with the 8000-step decay, and 5723.1, 9353.7 and 9345.6 on seeds 0-2 of an AMD EPYC,
# against 3789.8, 1857.0 and 4761.0 (higher on 5 of 6 seeds run on the same CPU); seeds 3 to 6
# there: 9327.7, 9355.4, 8669.6 and 9347.3. So 7 of 10 runs above 9000 against 1 of 6. The paper's
# values train the models 2 steps every 40 env steps, which over a 30000-step run is 1500 model
# updates.
# Measured (benchmarks/learning_check.py --env InvertedDoublePendulumXi-v0 --config
# inverteddoublependulum --set value_lr=V --steps 30000 --every 10000 --seeds 1 --first-seed N,
# 10 evaluation episodes; docs/RESULTS.md "InvertedDoublePendulumXi-v0"), at 10000 / 20000 /
# 30000 steps:
# - value_lr 3e-4: seed 0 351.9, 1927.3, 4869.2; seed 1 290.2, 1487.1, 9332.2; seed 2 503.3,
#   8435.9, 8444.8 (mean 7548.7 at 30000);
# - value_lr 1e-3: seed 0 6681.3, 6740.1, 8408.8; seed 1 3220.3, 5874.5, 1711.1; seed 2 682.6,
#   7526.4, 8435.8 (mean 6185.2); these ran as `--config invertedpendulum` when that preset
#   was this one at value lr 1e-3, the same config.
# P(3e-4 > 1e-3) = 0.78 [0.33, 1.00] at 30000 steps: 3e-4 learns slower and ends higher. SB3's
# TD3 is at 9318-9325 by then. The target of >= 9000 is met by one seed of three. The diagnosis
# of 1e-3's seed 1 puts the fault in the value: bias +141 and correlation 0.39 with the returns,
# with regret 0.04 of the spread.
# Not taken: value_updates_per_step 4 (the value lagged on seed 0: bias -240 at 30000 steps)
# ended at 7627.2, 3218.2 and 2384.2 on seeds 0-2 (seed 0 at 9297.6 by 20000 steps, seed 2 at
# 5608.2, both falling back), mean 4409.9 against 7548.7, P = 0.11 [0.00, 0.44].
# Not taken: value_n_step 10, side by side with the 8000-step decay on an AMD EPYC (Zen 3, no AMX):
# 4850.2, 838.4, 8309.8 against 3789.8, 1857.0, 4761.0 at 30000 steps on seeds 0-2 (mean 4666.1
# against 3469.3, P = 0.67 [0.00, 1.00]). On that CPU the preset itself ends lower than on the
# AMX machine above, on all three seeds: another fp32 rounding order, the same code.
# Not taken: value_n_step 10 with the paper's decay (the `invertedpendulum` preset as it is), on
# the AMD EPYC: 5791.4, 290.2, 9002.9 on seeds 0-2 against 5723.1, 9353.7, 9345.6 (P = 0.22).
base: invertedpendulum
value_n_step: 1
