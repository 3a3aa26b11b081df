"""Milliseconds per MVC decision: 200 starts x 10 Adam steps, paper network sizes, HalfCheetah dims.

Compares, at 1 and 2 threads, the eager autograd planner (`plan_reference`) with the fast
planner in fp32 and in bf16, and optionally `torch.compile` of the fast planner's step; a
faster path is only worth keeping if it chooses as well (see "Choice quality" below). The
run also prints how much CPU time a hypervisor took meanwhile, which skews timings on a VM.

    .venv/bin/python benchmarks/planner_speed.py [--repeats 30] [--compile] [--checkpoint DIR]
        [--gemm] [--batch] [--layers] [--states 20] [--bf16 auto|both]

`--batch` also prints the CPU time per state of one planner call on 1, 2, 4, 10, 25 and 100 states
(1 thread), as a ratio to one state per call and to the GEMM floor.

The GEMM floor is what the four widest GEMMs of every Adam step (the forward and backward
512 -> 512 layers of f_T and f_R, 200 rows each) cost for the 10 steps of one decision, timed
in the same run at the planner's dtype: no planner built on these GEMMs can be faster. Every
planner time is also printed as a ratio to it ("x floor").

`--bf16 auto` (the default) times bf16 only where `planner_bf16: auto` would pick it (a CPU with
AMX): on other CPUs PyTorch's bf16 GEMM has no fast kernel (it measured 1 GFLOP/s against 64 in
fp32 on an AMD EPYC with AVX2 only), and timing its planner would take hours. `--bf16 both`
times it anyway.

`--gemm` also prints the throughput of the planner's widest GEMM (M x 512 by 512 x 512) in fp32
and bf16 for M = 50 ... 3200, the floor under any planner on this CPU.

`--layers` also prints the CPU time of every GEMM of one Adam step at one state (the forward
`baddbmm` and backward `bmm` of each layer, at the stacked shapes the fast planner uses), in bf16
and in fp32, and what one Adam step's GEMMs would cost with each layer in its faster dtype.

Choice quality: the objective of each planner's choices, rescored in fp32, against the eager
planner's from the same random starts, as a relative gap of the mean and the share of states
within 1 % (on `--states` random states). The eager planner from other starts shows how much
the choice varies by itself. Untrained networks give objectives near 0, where a relative gap
is large for a tiny absolute one; `--checkpoint DIR` also compares on a trained run's
networks, at states its env visits.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import torch

from mvc_agent.config import MVCConfig, resolve_bf16
from mvc_agent.networks import MVCNetworks, folded_layers
from mvc_agent.planner import Planner, objective, plan_reference

OBS_DIM, ACT_DIM, STARTS, K, GAMMA = 17, 6, 200, 10, 0.99


def gemm_ms(m: int, dtype: torch.dtype, repeats: int) -> float:
    """Median wall ms of one (m, 512) x (512, 512) GEMM in `dtype` on the current threads."""
    a, w = torch.randn(m, 512).to(dtype), torch.randn(512, 512).to(dtype)
    for _ in range(3):
        a @ w
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        a @ w
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e3


def gemm_floor_ms(bf16: bool, repeats: int) -> float:
    """The GEMM floor of one decision: 4 widest GEMMs (200 rows) x K Adam steps, 1 thread."""
    torch.set_num_threads(1)
    return 4 * K * gemm_ms(STARTS, torch.bfloat16 if bf16 else torch.float32, repeats)


def gemm_throughput(repeats: int) -> None:
    """Median time and GFLOP/s of an (M, 512) x (512, 512) GEMM, fp32 and bf16, 1 thread."""
    torch.set_num_threads(1)
    print("GEMM (M x 512) @ (512 x 512), 1 thread:")
    for m in (50, 200, 800, 3200):
        cells = []
        for dtype in (torch.float32, torch.bfloat16):
            seconds = gemm_ms(m, dtype, repeats) / 1e3
            cells.append(f"{str(dtype).split('.')[1]} {seconds * 1e3:7.3f} ms "
                         f"{2 * m * 512 * 512 / seconds / 1e9:6.0f} GFLOP/s")
        print(f"  M = {m:4d}: " + "   ".join(cells))


def layer_gemms(repeats: int) -> None:
    """CPU time of each GEMM of one fast-planner Adam step at one state, bf16 against fp32."""
    torch.set_num_threads(1)
    nets = MVCNetworks(OBS_DIM, ACT_DIM, MVCConfig())
    sa = [w.shape for w, _ in folded_layers(nets.transition.net)]
    sa[0] = (sa[0][0], ACT_DIM)  # the action's part of the first layer; the state's is done once
    sa[-1] = (OBS_DIM, sa[-1][1])  # f_T and f_R stacked: f_R's 1 output padded to f_T's
    value = [w.shape for w, _ in folded_layers(nets.value)]
    # (name, G, K, N, bias): forward h (G, M, K) @ (G, K, N); backward grad (G, M, N) @ (G, N, K).
    gemms = [(f"f_T/f_R {k}->{n} fwd", 2, k, n, True) for n, k in sa]
    gemms += [(f"f_V {k}->{n} fwd", 1, k, n, True) for n, k in value]
    gemms += [(f"f_V {k}->{n} bwd", 1, n, k, False) for n, k in reversed(value)]
    gemms += [(f"f_T/f_R {k}->{n} bwd", 2, n, k, False) for n, k in reversed(sa)]
    print(f"GEMMs of one Adam step at 1 state ({STARTS} rows), 1 thread, CPU us, medians of "
          f"{repeats} rounds of 50 calls:")
    totals = {"bf16": 0.0, "fp32": 0.0, "best": 0.0}
    for name, g, k, n, bias in gemms:
        cells = {}
        for label, dtype in (("bf16", torch.bfloat16), ("fp32", torch.float32)):
            h, w = torch.randn(g, STARTS, k).to(dtype), torch.randn(g, k, n).to(dtype)
            b = torch.randn(g, 1, n).to(dtype)
            args = (b, h, w) if bias else (h, w)
            call = torch.baddbmm if bias else torch.bmm
            for _ in range(10):
                call(*args)
            times = []
            for _ in range(repeats):
                start = time.thread_time()
                for _ in range(50):
                    call(*args)
                times.append((time.thread_time() - start) / 50 * 1e6)
            cells[label] = statistics.median(times)
        totals["bf16"] += cells["bf16"]
        totals["fp32"] += cells["fp32"]
        totals["best"] += min(cells.values())
        print(f"  {name:26s} G={g}  bf16 {cells['bf16']:7.1f}  fp32 {cells['fp32']:7.1f}  "
              f"{2 * g * STARTS * k * n / 1e6:7.2f} MFLOP")
    print(f"  one Adam step: all bf16 {totals['bf16']:.0f} us, all fp32 {totals['fp32']:.0f} us, "
          f"each layer in its faster dtype {totals['best']:.0f} us "
          f"({totals['best'] / totals['bf16']:.2f} of all bf16)")


def batch_speed(repeats: int, dtypes: tuple[bool, ...]) -> None:
    """CPU time per state of a plan on n states, n = 1 ... 100, against one state per call.

    Interleaved: every round plans once at each n, so a change of load hits all alike."""
    torch.set_num_threads(1)
    torch.manual_seed(0)
    nets = MVCNetworks(OBS_DIM, ACT_DIM, MVCConfig())
    sizes = (1, 2, 4, 10, 25, 100)
    print(f"states per planner call, {STARTS} starts x {K} Adam steps, 1 thread, medians of "
          f"{repeats} interleaved rounds (CPU ms per state, its ratio to 1 state per call, "
          f"and to the GEMM floor):")
    for bf16 in dtypes:
        planner = Planner(nets, STARTS, 0.1, bf16)
        obs = {n: torch.randn(n, OBS_DIM) for n in sizes}
        generator = torch.Generator().manual_seed(0)
        times: dict[int, list[float]] = {n: [] for n in sizes}
        for round_ in range(repeats + 1):
            for n in sizes:
                start = time.thread_time()
                planner.plan(obs[n], K, GAMMA, None, generator)
                if round_:  # the first round warms up
                    times[n].append((time.thread_time() - start) * 1e3 / n)
        one = statistics.median(times[1])
        floor = gemm_floor_ms(bf16, repeats)
        cells = [f"{n}: {statistics.median(times[n]):5.1f} ({statistics.median(times[n]) / one:.2f}, "
                 f"{statistics.median(times[n]) / floor:.2f}x)" for n in sizes]
        print(f"  {'bf16' if bf16 else 'fp32'} (floor {floor:.1f} ms)  " + "  ".join(cells))


def visited_states(path: str, n: int) -> tuple[MVCNetworks, torch.Tensor, str]:
    """A trained run's networks and `n` states its env id visits under the run's noisy policy."""
    from mvc_agent.checkpoint import load_checkpoint
    from mvc_envs import make_env

    agent, _, manifest = load_checkpoint(path)
    env = make_env(manifest["env_id"])  # its default physics: the states only need to be typical
    obs, _ = env.reset(seed=0)
    states = []
    while len(states) < n:
        for _ in range(10):  # states 10 steps apart
            obs, _, terminated, truncated, _ = env.step(agent.act(obs, explore=True))
            if terminated or truncated:
                obs, _ = env.reset()
        states.append(torch.as_tensor(obs, dtype=torch.float32)[None])
    return agent.nets, torch.stack(states), f"trained networks of {manifest['env_id']} ({path})"


def quality(nets: MVCNetworks, states: torch.Tensor, variants: dict, reference: str) -> dict:
    """Per variant: mean objective of its choices (rescored in fp32) over the states, relative to
    the `reference` variant's from the same starts, and on how many states it is within 1 %."""
    def choices(fn):
        actions = [fn(s, i)[0] for i, s in enumerate(states)]
        with torch.no_grad():
            return [objective(nets, s, a, GAMMA, None).item()
                    for s, a in zip(states, actions, strict=True)]

    ref = choices(variants[reference])
    out = {}
    for name, fn in variants.items():
        got = ref if name == reference else choices(fn)
        within = sum(abs(g - r) <= 0.01 * abs(r) for g, r in zip(got, ref, strict=True))
        out[name] = (sum(got) / sum(ref) - 1.0, within)
    return out


def steal_ticks() -> int:
    """CPU time the hypervisor took from this machine so far (/proc/stat), 0 where unknown."""
    try:
        with open("/proc/stat") as f:
            return int(f.readline().split()[8])
    except (OSError, IndexError, ValueError):
        return 0


def planners(nets: MVCNetworks, compile_too: bool, dtypes: tuple[bool, ...]) -> dict:
    """The planners to compare, each as fn(obs, seed) -> (action, objective)."""
    def seeded(plan):
        return lambda obs, seed: plan(obs, K, GAMMA, generator=torch.Generator().manual_seed(seed))

    variants = {
        "eager autograd (fp32)": seeded(lambda obs, k, gamma, generator: plan_reference(
            nets, obs, k, gamma, starts=STARTS, generator=generator)),
    }
    default = resolve_bf16("auto")
    for bf16 in sorted(dtypes):
        label = f"fast {'bf16' if bf16 else 'fp32'}" + (" (default)" if bf16 == default else "")
        variants[label] = seeded(Planner(nets, STARTS, bf16=bf16).plan)
    if compile_too:
        for bf16, label in ((b, "bf16" if b else "fp32") for b in sorted(dtypes)):
            planner = Planner(nets, STARTS, bf16=bf16)
            # One graph per input shape and flag: 200 starts, the 8 rescored, with and without
            # the gradient, fp32 and bf16 weights.
            torch._dynamo.config.recompile_limit = 64
            planner._evaluate = torch.compile(Planner._evaluate, dynamic=False)
            variants[f"fast {label} + torch.compile"] = seeded(planner.plan)
    return variants


def print_quality(title: str, nets: MVCNetworks, states: torch.Tensor, compile_too: bool,
                  dtypes: tuple[bool, ...]) -> None:
    variants = planners(nets, compile_too, dtypes)
    reference = variants["eager autograd (fp32)"]
    # The eager planner from other random starts: how much the choice varies by itself.
    variants["eager, other starts"] = lambda obs, seed: reference(obs, seed + 1_000_000)
    print(f"choice quality on {title}, {len(states)} states, against the eager planner "
          f"from the same starts:")
    print(f"  {'variant':28s} {'mean objective':>15s} {'within 1 %':>11s}")
    for name, (mean_gap, within) in quality(nets, states, variants, "eager autograd (fp32)").items():
        print(f"  {name:28s} {mean_gap * 100:+14.2f}% {within:>6d}/{len(states)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--states", type=int, default=20, help="States to compare choices on.")
    parser.add_argument("--compile", action="store_true", help="Also time torch.compile.")
    parser.add_argument("--checkpoint", help="Also compare choices on this run's networks.")
    parser.add_argument("--gemm", action="store_true", help="Also time the widest GEMM alone.")
    parser.add_argument("--batch", action="store_true", help="Also time plans of many states.")
    parser.add_argument("--layers", action="store_true",
                        help="Also time each GEMM of one Adam step, bf16 against fp32.")
    parser.add_argument("--bf16", choices=("auto", "both"), default="auto",
                        help="auto: time the bf16 planner only where planner_bf16 'auto' picks "
                             "it (a CPU with AMX); both: on any CPU.")
    args = parser.parse_args()
    dtypes = (True, False) if args.bf16 == "both" or resolve_bf16("auto") else (False,)
    torch.set_flush_denormal(True)
    if args.gemm:
        gemm_throughput(args.repeats)
    if args.batch:
        batch_speed(args.repeats, dtypes)
    if args.layers:
        layer_gemms(args.repeats)
    torch.manual_seed(0)
    nets = MVCNetworks(OBS_DIM, ACT_DIM, MVCConfig())
    variants = planners(nets, args.compile, dtypes)
    obs = torch.randn(1, OBS_DIM)
    floor = {bf16: gemm_floor_ms(bf16, args.repeats) for bf16 in dtypes}

    print(f"planner speed: {STARTS} starts x {K} Adam steps, obs {OBS_DIM}, act {ACT_DIM}, "
          f"paper sizes (f_T, f_R 2x512; f_V 256-256-128-128); torch {torch.__version__}, "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}")
    # Interleaved rounds (each variant once per round), so a change of load hits all alike.
    # Wall time, and on 1 thread also the thread's CPU time, which leaves out what a hypervisor
    # takes (where the kernel accounts steal time, as Linux guests do).
    wall = {(name, threads): [] for name in variants for threads in (1, 2)}
    cpu = {name: [] for name in variants}
    steal = {}
    for threads in (1, 2):
        torch.set_num_threads(threads)
        for fn in variants.values():
            fn(obs, 0), fn(obs, 0)  # warm-up
        ticks, start_all = steal_ticks(), time.perf_counter()
        for _ in range(args.repeats):
            for name, fn in variants.items():
                start, start_cpu = time.perf_counter(), time.thread_time()
                fn(obs, 0)
                wall[name, threads].append((time.perf_counter() - start) * 1e3)
                if threads == 1:
                    cpu[name].append((time.thread_time() - start_cpu) * 1e3)
        ticks_per_s = os.sysconf("SC_CLK_TCK") * (os.cpu_count() or 1)
        steal[threads] = (steal_ticks() - ticks) / ticks_per_s / (time.perf_counter() - start_all)
    print(f"medians of {args.repeats} interleaved rounds; CPU time stolen by the hypervisor "
          f"meanwhile: {steal[1] * 100:.0f} % (1 thread), {steal[2] * 100:.0f} % (2 threads)")
    print("  GEMM floor per decision (1 thread): " + ", ".join(
        f"{'bf16' if bf16 else 'fp32'} {ms:.1f} ms" for bf16, ms in floor.items()))
    print(f"  {'variant':28s} {'1 thread ms':>12s} {'(CPU ms)':>9s} {'2 threads ms':>13s} "
          f"{'x eager (1 thread CPU)':>23s} {'x floor':>8s}")
    eager = statistics.median(cpu["eager autograd (fp32)"])
    for name in variants:
        ms = [statistics.median(wall[name, threads]) for threads in (1, 2)]
        cpu_ms = statistics.median(cpu[name])
        own = floor["bf16" in name and True in floor]
        print(f"  {name:28s} {ms[0]:12.1f} {cpu_ms:9.1f} {ms[1]:13.1f} {eager / cpu_ms:22.2f}x "
              f"{cpu_ms / own:7.2f}x")

    torch.set_num_threads(1)
    print_quality("untrained networks (objectives near 0)", nets,
                  torch.randn(args.states, 1, OBS_DIM), args.compile, dtypes)
    if args.checkpoint:
        trained, states, title = visited_states(args.checkpoint, args.states)
        print_quality(title, trained, states, args.compile, dtypes)


if __name__ == "__main__":
    main()
