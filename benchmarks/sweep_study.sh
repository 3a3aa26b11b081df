#!/usr/bin/env bash
# The sweeps and the split bench of docs/RESULTS.md ("Generalisation: sweeps and splits"), from
# scratch: train the policies, sweep them, run the split bench, time the sweep. About 1.5 hours
# on 2 cores (most of it training SAC and TD3 on HalfCheetah); results land in results/sweeps,
# results/split_bench, and copies of what RESULTS quotes in docs/data/sweeps.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
MVC=.venv/bin/mvc
OUT=results/sweeps
for agent in TD3 SAC; do
  $PY benchmarks/train_policy.py --agent sb3:$agent --env HalfCheetahXi-v0 --steps 50000 \
      --out $OUT/${agent,,}_halfcheetah.zip
done
$PY benchmarks/train_policy.py --agent sb3:TD3 --env PendulumXi-v0 --steps 15000 --out $OUT/td3_pendulum.zip
$MVC train --env PendulumXi-v0 --steps 5000 --out $OUT/mvc_pendulum --eval-every -1
for agent in TD3 SAC; do
  $MVC sweep $OUT/${agent,,}_halfcheetah.zip --agent sb3:$agent --env HalfCheetahXi-v0 --split grid \
      --episodes 10 --out $OUT/${agent,,}_halfcheetah_grid
done
$MVC sweep $OUT/td3_pendulum.zip --agent sb3:TD3 --env PendulumXi-v0 --split grid --episodes 10 \
    --out $OUT/td3_pendulum_grid
$MVC sweep $OUT/mvc_pendulum --env PendulumXi-v0 --split grid --episodes 10 --out $OUT/mvc_pendulum_grid
$MVC bench --split extrapolation --env PendulumXi-v0 --agent sb3:TD3 --agent sb3:SAC --seeds 3 \
    --source-steps 10000 --target-steps 1 --eval-every 2000 --eval-episodes 10 --out results/split_bench
$MVC report results/split_bench --out results/split_bench/report.md
$PY benchmarks/sweep_speed.py --policy $OUT/td3_halfcheetah.zip --agent sb3:TD3 --json $OUT/sweep_speed.json
mkdir -p docs/data/sweeps
for run in td3_halfcheetah_grid sac_halfcheetah_grid td3_pendulum_grid mvc_pendulum_grid; do
  mkdir -p docs/data/sweeps/$run && cp $OUT/$run/sweep.{json,csv,png} docs/data/sweeps/$run/
done
cp results/split_bench/report.md docs/data/sweeps/split_bench_report.md
