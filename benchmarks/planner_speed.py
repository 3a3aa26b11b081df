"""Milliseconds per MVC decision: 200 starts x 10 Adam steps, paper network sizes, HalfCheetah dims.

Compares, at 1 and 2 threads, the eager autograd planner (`plan_reference`) with the fast
planner in fp32 and in bf16, and optionally `torch.compile` of the fast fp32 step. Each row
reports the objective of the chosen action (scored in fp32) relative to the eager result over
the same random starts, so a faster path is only kept if it chooses as well.

    .venv/bin/python benchmarks/planner_speed.py [--repeats 30] [--compile] [--checkpoint DIR] [--gemm]

`--gemm` also prints the throughput of the planner's widest GEMM (M x 512 by 512 x 512) in fp32
and bf16 for M = 50 ... 3200, the floor under any planner on this CPU.

Untrained networks give objectives near 0, where a relative gap is large for a tiny absolute
one; `--checkpoint` also compares the chosen objectives on a trained run's networks and states
from its replay buffer (saved with --save-buffer) or from N(0, 1).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import torch

from mvc_agent.config import MVCConfig
from mvc_agent.networks import MVCNetworks
from mvc_agent.planner import Planner, objective, plan_reference

OBS_DIM, ACT_DIM, STARTS, K, GAMMA = 17, 6, 200, 10, 0.99


def gemm_throughput(repeats: int) -> None:
    """Median time and GFLOP/s of an (M, 512) x (512, 512) GEMM, fp32 and bf16, 1 thread."""
    torch.set_num_threads(1)
    print("GEMM (M x 512) @ (512 x 512), 1 thread:")
    for m in (50, 200, 800, 3200):
        cells = []
        for dtype in (torch.float32, torch.bfloat16):
            a, w = torch.randn(m, 512).to(dtype), torch.randn(512, 512).to(dtype)
            for _ in range(3):
                a @ w
            times = []
            for _ in range(repeats):
                start = time.perf_counter()
                a @ w
                times.append(time.perf_counter() - start)
            seconds = statistics.median(times)
            cells.append(f"{str(dtype).split('.')[1]} {seconds * 1e3:7.3f} ms "
                         f"{2 * m * 512 * 512 / seconds / 1e9:6.0f} GFLOP/s")
        print(f"  M = {m:4d}: " + "   ".join(cells))


def trained_quality(path: str, n: int) -> None:
    """Objective gap of the bf16 planner's choices against fp32 on a trained checkpoint."""
    from mvc_agent.checkpoint import load_checkpoint

    agent, _, manifest = load_checkpoint(path)
    nets = agent.nets
    if len(agent.replay) >= n:
        states = agent.replay.obs[torch.linspace(0, len(agent.replay) - 1, n).long()]
    else:
        states = torch.randn(n, agent.obs_dim)
    gaps, same = [], 0
    for i, s in enumerate(states):
        s = s[None]
        a32, j32 = Planner(nets, STARTS, bf16=False).plan(
            s, K, GAMMA, generator=torch.Generator().manual_seed(i))
        a16, _ = Planner(nets, STARTS, bf16=True).plan(
            s, K, GAMMA, generator=torch.Generator().manual_seed(i))
        with torch.no_grad():
            j16 = objective(nets, s[:, None, :], a16[:, None, :], GAMMA, None).item()
        gaps.append(abs(j16 - j32.item()) / max(abs(j32.item()), 1e-8))
        same += int(torch.allclose(a16, a32, atol=1e-3))
    print(f"trained networks of {manifest['env_id']} ({path}), {n} states: bf16 vs fp32 choice, "
          f"max objective gap {max(gaps) * 100:.4f}%, same action {same}/{n}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--states", type=int, default=20, help="States to compare objectives on.")
    parser.add_argument("--compile", action="store_true", help="Also time torch.compile.")
    parser.add_argument("--checkpoint", help="Also compare objectives on this run's networks.")
    parser.add_argument("--gemm", action="store_true", help="Also time the widest GEMM alone.")
    args = parser.parse_args()
    if args.gemm:
        gemm_throughput(args.repeats)
    if args.checkpoint:
        trained_quality(args.checkpoint, args.states)
    torch.set_flush_denormal(True)
    torch.manual_seed(0)
    nets = MVCNetworks(OBS_DIM, ACT_DIM, MVCConfig())
    states = torch.randn(args.states, 1, OBS_DIM)

    def reference(obs, seed):
        return plan_reference(nets, obs, K, GAMMA, starts=STARTS,
                              generator=torch.Generator().manual_seed(seed))

    fast32, fast16 = Planner(nets, STARTS, bf16=False), Planner(nets, STARTS, bf16=True)
    variants = {
        "eager autograd (fp32)": reference,
        "fast fp32": lambda obs, seed: fast32.plan(obs, K, GAMMA,
                                                   generator=torch.Generator().manual_seed(seed)),
        "fast bf16 (default)": lambda obs, seed: fast16.plan(
            obs, K, GAMMA, generator=torch.Generator().manual_seed(seed)),
    }
    if args.compile:
        for bf16, label in ((False, "fp32"), (True, "bf16")):
            planner = Planner(nets, STARTS, bf16=bf16)
            planner._evaluate = torch.compile(Planner._evaluate, dynamic=False)
            variants[f"fast {label} + torch.compile"] = (
                lambda obs, seed, planner=planner: planner.plan(
                    obs, K, GAMMA, generator=torch.Generator().manual_seed(seed)))

    # Quality: objective of each variant's choice, rescored in fp32, against the eager choice.
    quality = {}
    ref_values = [reference(s, i)[1].item() for i, s in enumerate(states)]
    for name, fn in variants.items():
        gaps, same = [], 0
        for i, s in enumerate(states):
            action, _ = fn(s, i)
            ref_action, _ = reference(s, i)
            with torch.no_grad():
                value = objective(nets, s, action, GAMMA, None).item()
            gaps.append(abs(value - ref_values[i]) / max(abs(ref_values[i]), 1e-8))
            same += int(torch.allclose(action, ref_action, atol=1e-3))
        quality[name] = (max(gaps), same)

    print(f"planner speed: {STARTS} starts x {K} Adam steps, obs {OBS_DIM}, act {ACT_DIM}, "
          f"paper sizes (f_T, f_R 2x512; f_V 256-256-128-128); torch {torch.__version__}, "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}")
    print(f"medians of {args.repeats} interleaved rounds")
    print(f"{'variant':28s} {'1 thread ms':>12s} {'2 threads ms':>13s} "
          f"{'max objective gap':>18s} {'same action':>12s}")
    obs = states[0]
    # Interleaved rounds (each variant once per round), so a change of load hits all alike.
    times = {(name, threads): [] for name in variants for threads in (1, 2)}
    for threads in (1, 2):
        torch.set_num_threads(threads)
        for fn in variants.values():
            fn(obs, 0), fn(obs, 0)  # warm-up
        for _ in range(args.repeats):
            for name, fn in variants.items():
                start = time.perf_counter()
                fn(obs, 0)
                times[name, threads].append((time.perf_counter() - start) * 1e3)
    for name in variants:
        ms = [statistics.median(times[name, threads]) for threads in (1, 2)]
        gap, same = quality[name]
        print(f"{name:28s} {ms[0]:12.1f} {ms[1]:13.1f} {gap * 100:17.3f}% "
              f"{same:>6d}/{len(states)}")


if __name__ == "__main__":
    main()
