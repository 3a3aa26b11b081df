"""Fig. 2 of the paper on the illustrative MDP: policy gradient stays, value iteration switches.

Regenerates ``docs/toy_transfer.png`` and ``docs/data/toy_transfer.json`` (the traces of the
default setting: REINFORCE with 10 episodes per iteration, unclipped actions, seeds 0..9), and
``docs/data/toy_transfer_sensitivity.json``: how often REINFORCE escapes to the new path when the
batch size or the action clipping is changed. Prints every number ``docs/RESULTS.md`` quotes.
The computing is ``mvc_bench.toy``'s (as for ``mvc toy``); this script only prints and writes.

    .venv/bin/python benchmarks/toy_transfer.py [--seeds 10] [--out docs]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from mvc_bench import toy


def main() -> None:
    """Run the default setting and the sensitivity settings; write and print the results."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="REINFORCE seeds 0..N-1")
    parser.add_argument("--out", type=Path, default=Path("docs"), help="folder for PNG and data/")
    args = parser.parse_args()
    if args.seeds < 1:
        parser.error("--seeds must be at least 1")

    start = time.perf_counter()
    traces = toy.transfer_traces(seeds=args.seeds)
    png, data = toy.write_results(traces, args.out)
    seconds = time.perf_counter() - start

    for name, optimum in (("source", traces.source_optimum), ("target", traces.target_optimum)):
        print(f"{name} (f1, f2) = ({getattr(traces, name).f1}, {getattr(traces, name).f2}): "
              f"V* = {optimum['V']}, a* = {optimum['a']}")
    default = toy.summarise(traces)
    print(f"REINFORCE, {args.seeds} seeds, {traces.config['pg_iterations']} iterations x "
          f"{traces.config['episodes_per_iteration']} episodes, lr {traces.config['pg_step_size']}: "
          f"final mu(s0) mean {default['final_mu_s0_mean']} "
          f"[{default['final_mu_s0_min']}, {default['final_mu_s0_max']}], "
          f"sigma(s0) {default['final_sigma_s0_mean']}, largest mu(s0) seen "
          f"{default['largest_mu_s0_seen']}, exact J of the final policy "
          f"{default['final_expected_return_mean']} (old path's best 0.4, new path's 0.6)")
    print(f"PG escapes to path_2 (final mu(s0) > 0): {default['escaped']}/{args.seeds} seeds")
    print(f"VI (lr {traces.config['vi_step_size']}): greedy a(s0) = "
          f"{traces.vi.greedy[:4, toy.S0].tolist()} at iterations 0-3; on path_2 from iteration "
          f"{traces.vi_switch_iteration()}; V after {traces.config['vi_iterations']} sweeps = "
          f"{np.round(traces.vi.values[-1], 4).tolist()}")
    print(f"wrote {png}, {data} ({seconds:.1f} s)")

    rows = [default, *toy.sensitivity(args.seeds)]
    print("sensitivity (same seeds, 20000 iterations each):")
    for row in rows:
        print(f"  episodes {row['episodes_per_iteration']:>3}, clip_actions {row['clip_actions']!s:>5}: "
              f"escaped {row['escaped']}/{row['seeds']}, final mu(s0) mean {row['final_mu_s0_mean']}, "
              f"sigma(s0) {row['final_sigma_s0_mean']}, largest mu(s0) seen {row['largest_mu_s0_seen']}, "
              f"J {row['final_expected_return_mean']}")
    sensitivity = args.out / "data" / "toy_transfer_sensitivity.json"
    sensitivity.write_text(json.dumps(rows, indent=1) + "\n")
    print(f"wrote {sensitivity} ({time.perf_counter() - start:.1f} s in all)")


if __name__ == "__main__":
    main()
