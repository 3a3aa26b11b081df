"""`mvc demo` on several seeds, with the bf16 planner on or off: the demo's four numbers per
seed, its wall time, and the demo's targets (trained >= -200; fine-tuned at least 150 better
than zero-shot).

    .venv/bin/python benchmarks/demo_seeds.py [--seeds 5] [--first-seed 0] [--bf16 on off]
        [--config pendulum] [--threads 1] [--json out.json]

Each run is `mvc_agent.demo.run_demo` with the demo's defaults (6000 source steps, 2000 on
PendulumXi-Harder-v0, 5 evaluation episodes), checkpoints in a temporary directory. The bf16
setting only acts where the planner takes Adam steps (k > 0: the fine-tuning phase with
`transfer_k` > 0; the `pendulum` preset fine-tunes at k = 0, where both settings give the same
numbers), so with both settings asked for, each seed trains once with the first and
fine-tunes its saved source checkpoint again with the second (`mvc_agent.demo.fine_tune`).
Threads: 1, or `--threads`.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import tempfile
import time
from pathlib import Path

import torch

from mvc_agent import MVC, load_config
from mvc_agent.demo import CONFIG, SOURCE_ENV, fine_tune, run_demo
from mvc_agent.loop import make_env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--bf16", nargs="+", choices=["on", "off"], default=["on", "off"])
    parser.add_argument("--config", default=CONFIG)
    parser.add_argument("--steps", type=int, default=6000, help="source steps (a third more on the target)")
    parser.add_argument("--json", default=None)
    parser.add_argument("--threads", type=int, default=1, help="torch threads (as mvc demo --threads)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.set_flush_denormal(True)
    rows = []
    base = load_config(args.config)
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        with tempfile.TemporaryDirectory() as root:
            for i, bf16 in enumerate(args.bf16):
                config = dataclasses.replace(base, planner_bf16=bf16 == "on")
                tic = time.perf_counter()
                if i == 0:
                    r = run_demo(root, steps=args.steps, seed=seed, config=config)
                    trained, zero_shot, fine_tuned = r.trained, r.zero_shot, r.fine_tuned
                else:
                    model = MVC.load(r.source_dir, env=make_env(SOURCE_ENV), config=config)
                    zero_shot, fine_tuned = fine_tune(model, Path(root) / f"transfer-{bf16}",
                                                      r.transfer_steps, r.episodes)
                rows.append({"bf16": bf16, "seed": seed, "trained": trained,
                             "zero_shot": zero_shot, "fine_tuned": fine_tuned,
                             "wall_s": time.perf_counter() - tic})
                print(" ".join(f"{k} {v:.1f}" if isinstance(v, float) else f"{k} {v}"
                               for k, v in rows[-1].items()), flush=True)
    print(f"mvc demo ({args.config} preset), {args.steps} + {args.steps // 3} steps, 5 evaluation "
          "episodes")
    print("wall s: the whole demo for the first bf16 setting, the fine-tuning phase for the other")
    print(f"{'bf16':>4} {'seed':>4} {'trained':>8} {'zero-shot':>10} {'fine-tuned':>11} "
          f"{'gain':>7} {'wall s':>7}")
    for r in rows:
        print(f"{r['bf16']:>4} {r['seed']:>4} {r['trained']:>8.1f} {r['zero_shot']:>10.1f} "
              f"{r['fine_tuned']:>11.1f} {r['fine_tuned'] - r['zero_shot']:>7.1f} "
              f"{r['wall_s']:>7.0f}")
    for bf16 in args.bf16:
        mine = [r for r in rows if r["bf16"] == bf16]
        trained = sum(r["trained"] >= -200 for r in mine)
        gained = sum(r["fine_tuned"] - r["zero_shot"] >= 150 for r in mine)
        print(f"bf16 {bf16}: trained >= -200 on {trained}/{len(mine)} seeds; fine-tuned >= "
              f"zero-shot + 150 on {gained}/{len(mine)}; median wall "
              f"{statistics.median(r['wall_s'] for r in mine):.0f} s")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
