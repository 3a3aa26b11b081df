"""Steps/s and construction time of each Xi env beside its reference env, measured in one run.

    python benchmarks/env_speed.py [--steps 5000] [--rounds 7] [--envs HopperXi-v0 AntXi-v0 ...]

Per env, stepped with the same pre-drawn random actions in interleaved rounds, in alternating
order (medians over rounds; ratios are Xi / reference). Times are the CPU time of this process,
so that the other users of a shared machine do not count:

- ``xi`` vs ``ref``: the Xi env at default physics vs its reference (Gymnasium's v5 env, or
  classic Pendulum-v1);
- ``harder`` vs ``ref@harder``: the Xi env at perturbed physics vs the reference env class
  running the very same compiled model (swapped in), so that both simulate the same physics and
  the ratio measures only the cost of the Xi env's code (classic Pendulum-v1 gets m, l, g set).
  The perturbation is Table 2 Harder where the env has it, else the ``shift`` suite's
  GravityDouble; the Swimmer and the Pusher have neither and get no such column.

Construction is ``gym.make`` + ``reset``, median of ``--rounds * 3`` builds, at default and at
the perturbed physics, against the reference's ``gym.make``.

``ref/ref`` is the control: a second instance of the reference, stepped the same way, against
the first. Its distance from 1 is the measurement's noise on this machine.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import mvc_envs


def steps_per_second(env: gym.Env, actions: np.ndarray) -> float:
    env.reset(seed=0)
    start = time.process_time()
    for a in actions:
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    return len(actions) / (time.process_time() - start)


def same_physics_reference(ref_id: str, xi_env: gym.Env) -> gym.Env:
    """The reference env class running the Xi env's (perturbed) physics."""
    env = gym.make(ref_id)
    ref, xi = env.unwrapped, xi_env.unwrapped
    if hasattr(ref, "model"):
        import mujoco

        ref.model, ref.data = xi.model, mujoco.MjData(xi.model)
    else:  # classic Pendulum-v1
        ref.m, ref.l = xi.xi["mass"]["rod"], xi.xi["length"]["rod"]
        ref.g = -xi.xi["gravity"]
    return env


def perturbed_id(base: str) -> str | None:
    """Table 2 Harder where the env has it, else the shift suite's GravityDouble, else none."""
    for variant, suite in (("harder", "table2"), ("gravity_double", "shift")):
        try:
            return mvc_envs.variant_id(base, variant, suite=suite)
        except ValueError:
            continue
    return None


def build_seconds(env_id: str) -> float:
    start = time.process_time()
    env = gym.make(env_id)
    env.reset(seed=0)
    elapsed = time.process_time() - start
    env.close()
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--envs", nargs="*", default=list(mvc_envs.ENVS), help="Xi ids (default: all)")
    args = parser.parse_args()

    rows = []
    for base in args.envs:
        ids = {"xi": base, "ref": mvc_envs.reference_id(base)}
        perturbed = perturbed_id(base)
        if perturbed:
            ids["xi-harder"] = perturbed
        envs = {k: gym.make(v) for k, v in ids.items()}
        envs["ref2"] = gym.make(ids["ref"])  # the control: the reference against itself
        if perturbed:
            envs["ref@harder"] = same_physics_reference(ids["ref"], envs["xi-harder"])
        space = envs["ref"].action_space
        rng = np.random.default_rng(0)
        actions = rng.uniform(space.low, space.high, size=(args.steps, *space.shape)).astype(np.float32)
        speeds: dict[str, list[float]] = {k: [] for k in envs}
        builds: dict[str, list[float]] = {k: [] for k in ids}
        for r in range(args.rounds):
            # Alternate the order from round to round, so a drift in the machine's load (2 shared
            # cores) does not favour whichever env runs first.
            order = list(envs.items()) if r % 2 == 0 else list(envs.items())[::-1]
            for k, env in order:
                speeds[k].append(steps_per_second(env, actions))
            for _ in range(3):
                for k, env_id in ids.items():
                    builds[k].append(build_seconds(env_id))
        med = {k: statistics.median(v) for k, v in speeds.items()}
        bmed = {k: statistics.median(v) * 1e3 for k, v in builds.items()}
        rows.append((base, ids["ref"], med, bmed))

    header = (
        f"{'env':<30}{'reference':<26}{'ref steps/s':>12}{'xi':>10}{'ratio':>7}{'ref@harder':>11}"
        f"{'harder':>10}{'ratio':>7}"
        f"{'ref ms':>8}{'xi ms':>7}{'ratio':>7}{'harder ms':>10}{'ratio':>7}{'ref/ref':>9}"
    )
    print(header)
    for base, ref, s, b in rows:
        line = f"{base:<30}{ref:<26}{s['ref']:>12.0f}{s['xi']:>10.0f}{s['xi'] / s['ref']:>7.3f}"
        if "xi-harder" in s:
            line += (f"{s['ref@harder']:>11.0f}{s['xi-harder']:>10.0f}"
                     f"{s['xi-harder'] / s['ref@harder']:>7.3f}")
        else:
            line += f"{'-':>11}{'-':>10}{'-':>7}"
        line += f"{b['ref']:>8.2f}{b['xi']:>7.2f}{b['xi'] / b['ref']:>7.2f}"
        if "xi-harder" in b:
            line += f"{b['xi-harder']:>10.2f}{b['xi-harder'] / b['ref']:>7.2f}"
        else:
            line += f"{'-':>10}{'-':>7}"
        print(line + f"{s['ref2'] / s['ref']:>9.3f}")


if __name__ == "__main__":
    main()
