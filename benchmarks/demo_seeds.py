"""`mvc demo` on several seeds, with the bf16 planner on or off: the demo's four numbers per
seed, its wall time, and the demo's targets (trained >= -200; fine-tuned at least 150 better
than zero-shot).

    .venv/bin/python benchmarks/demo_seeds.py [--seeds 5] [--first-seed 0] [--bf16 on off]
        [--steps 5000] [--target-steps 3000] [--config pendulum] [--threads 1] [--update-threads 1]
        [--json out.json] [--sources DIR] [--transfer-set FIELD=VALUE ...]

Each seed runs the two phases of `mvc_agent.demo` with the demo's defaults (5000 source steps,
3000 on PendulumXi-Harder-v0, 5 evaluation episodes): `train_source` saves the source
checkpoint, and `fine_tune` fine-tunes it, loaded, once per bf16 setting. The bf16 setting
only acts where the planner takes Adam steps (k > 0: the fine-tuning phase with `transfer_k` >
0; the `pendulum` preset fine-tunes at k = 0, where both settings give the same numbers), so
the source trains with the first setting asked for. Threads: 1, or `--threads`; updates side
by side with `--update-threads 2` (the same numbers, in less time where a second core is free).

Levers of the fine-tuning: `--sources DIR` keeps each seed's source in DIR/seed_N/source and
reuses one found there, so several fine-tunings can start from the same sources (each
fine-tuned checkpoint is kept beside it, in DIR/seed_N/transfer-BF16[-FIELD=VALUE...], for
`benchmarks/diagnose.py`); and
`--transfer-set FIELD=VALUE` fine-tunes with other values of the fields a trained agent can
change (`mvc_agent.agent.RETUNABLE`: the planner's, and the value's and the models' update
schedules).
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
from learning_check import config_with, machine

from mvc_agent import MVC
from mvc_agent.demo import CONFIG, SOURCE_ENV, STEPS, default_transfer_steps, fine_tune, train_source
from mvc_envs import make_env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--bf16", nargs="+", choices=["on", "off"], default=["on", "off"])
    parser.add_argument("--config", default=CONFIG)
    parser.add_argument("--steps", type=int, default=STEPS, help="source steps")
    parser.add_argument("--target-steps", type=int, default=None,
                        help="fine-tuning steps (default: three fifths of --steps, as mvc demo)")
    parser.add_argument("--json", default=None)
    parser.add_argument("--threads", type=int, default=1, help="torch threads (as mvc demo --threads)")
    parser.add_argument("--update-threads", type=int, choices=[1, 2], default=1,
                        help="as mvc demo --update-threads")
    parser.add_argument("--sources", default=None,
                        help="keep (and reuse) each seed's source checkpoint in DIR/seed_N/source")
    parser.add_argument("--transfer-set", action="append", default=[], metavar="FIELD=VALUE",
                        help="fine-tune with this value of a retunable field (YAML value)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.set_flush_denormal(True)
    rows, transfer_steps = [], args.transfer_steps or default_transfer_steps(args.steps)
    base, tuned = config_with(args.config, []), config_with(args.config, args.transfer_set)
    label = "".join(f"-{item}" for item in args.transfer_set)  # of the fine-tuned checkpoints
    label += f"-{transfer_steps}" if args.transfer_steps else ""
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        with tempfile.TemporaryDirectory() as tmp:
            root = Path(args.sources) / f"seed_{seed}" if args.sources else Path(tmp)
            source, source_s = root / "source", None
            if source.exists():
                metrics = MVC.load(source).metrics
                untrained, trained = metrics[0]["eval_mean"], metrics[-1]["eval_mean"]
            else:
                tic = time.perf_counter()
                config = dataclasses.replace(base, planner_bf16=args.bf16[0] == "on")
                _, untrained, trained = train_source(source, args.steps, seed, 5, config,
                                                      update_threads=args.update_threads)
                source_s = time.perf_counter() - tic
            for bf16 in args.bf16:
                config = dataclasses.replace(tuned, planner_bf16=bf16 == "on")
                tic = time.perf_counter()
                model = MVC.load(source, env=make_env(SOURCE_ENV), config=config,
                                 update_threads=args.update_threads)
                zero_shot, fine_tuned = fine_tune(model, root / f"transfer-{bf16}{label}",
                                                  transfer_steps, 5)
                rows.append({"bf16": bf16, "seed": seed, "untrained": untrained, "trained": trained,
                             "zero_shot": zero_shot, "fine_tuned": fine_tuned,
                             "source_s": source_s, "transfer_s": time.perf_counter() - tic})
                print(" ".join(f"{k} {v:.1f}" if isinstance(v, float) else f"{k} {v}"
                               for k, v in rows[-1].items()), flush=True)
    print(f"mvc demo ({args.config} preset"
          f"{', fine-tuned with ' + ' '.join(args.transfer_set) if args.transfer_set else ''}), "
          f"{args.steps} + {transfer_steps} steps, 5 evaluation episodes")
    print("source s: the source's training (- where a saved source was reused); transfer s: "
          "the fine-tuning phase")
    print(f"{'bf16':>4} {'seed':>4} {'trained':>8} {'zero-shot':>10} {'fine-tuned':>11} "
          f"{'gain':>7} {'source s':>9} {'transfer s':>11}")
    for r in rows:
        source_s = "-" if r["source_s"] is None else f"{r['source_s']:.0f}"
        print(f"{r['bf16']:>4} {r['seed']:>4} {r['trained']:>8.1f} {r['zero_shot']:>10.1f} "
              f"{r['fine_tuned']:>11.1f} {r['fine_tuned'] - r['zero_shot']:>7.1f} "
              f"{source_s:>9} {r['transfer_s']:>11.0f}")
    for bf16 in args.bf16:
        mine = [r for r in rows if r["bf16"] == bf16]
        trained = sum(r["trained"] >= -200 for r in mine)
        gained = sum(r["fine_tuned"] - r["zero_shot"] >= 150 for r in mine)
        print(f"bf16 {bf16}: trained >= -200 on {trained}/{len(mine)} seeds; fine-tuned >= "
              f"zero-shot + 150 on {gained}/{len(mine)}; median fine-tuning wall "
              f"{statistics.median(r['transfer_s'] for r in mine):.0f} s")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"config": args.config, "transfer_set": args.transfer_set, **machine(),
                       "steps": args.steps, "transfer_steps": transfer_steps, "rows": rows},
                      f, indent=1)


if __name__ == "__main__":
    main()
