# InvertedDoublePendulumXi-v0 and its variants (`mvc train InvertedDoublePendulumXi-v0` picks it):
# the `invertedpendulum` levers, unchanged. These are normalise, models trained every step,
# 1000 random warm-up steps, k = 0 from scratch and transfer_k 3. The paper's values train the
# models 2 steps every 40 env steps, which over a 30000-step run is 1500 model updates.
# Measured (benchmarks/learning_check.py --env InvertedDoublePendulumXi-v0 --config
# invertedpendulum --steps 30000 --every 10000, 10 evaluation episodes; docs/RESULTS.md
# "InvertedDoublePendulumXi-v0"), at 10000 / 20000 / 30000 steps:
# - seed 0: 6681.3, 6740.1, 8408.8;
# - seed 1: 3220.3, 5874.5, 1711.1;
# - seed 2: 682.6, 7526.4, 8435.8.
# SB3's TD3 is at 9318-9325 by then. The target of >= 9000 is missed. Seed 1's diagnosis puts
# the fault in the value: bias +141 and correlation 0.39 with the returns, with regret 0.04 of
# the spread.
base: invertedpendulum
