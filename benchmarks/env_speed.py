"""Steps/s and construction time of each Xi env beside its reference env, measured in one run.

    python benchmarks/env_speed.py [--steps 5000] [--rounds 7] [--family all|gym|dmc] [--only TEXT]
                                   [--envs HopperXi-v0 dmc/CheetahRunXi-v0 ...]

Per env, stepped with the same pre-drawn random actions in interleaved rounds, in alternating
order (medians over rounds; ratios are Xi / reference). Times are the CPU time of this process
(``time.process_time``), so that the other users of a shared machine do not count:

- ``xi`` vs ``ref``: the Xi env at default physics vs its reference (Gymnasium's v5 env, or
  classic Pendulum-v1);
- ``harder`` vs ``ref@harder``: the Xi env at perturbed physics vs the reference env class
  running the very same compiled model (swapped in), so that both simulate the same physics and
  the ratio measures only the cost of the Xi env's code (classic Pendulum-v1 gets m, l, g set).
  The perturbation is Table 2 Harder where the env has it, else the ``shift`` suite's
  GravityDouble; the Swimmer and the Pusher have neither and get no such column.

Construction is ``gym.make`` + ``reset``, the median over rounds of the median of 3 builds, at default and at
the perturbed physics, against the reference's ``gym.make``.

``ref/ref`` is the control: a second instance of the reference, stepped the same way, against
the first. Its distance from 1 is the measurement's noise on this machine.

The dm_control ids (``dmc/...``) get a table of their own, against ``suite.load`` and Shimmy's
wrapper of it (``gym.make("dm_control/<domain>-<task>-v0")``), all stepped by the same actions:

- ``xi`` (the id's default ``Box`` observation) vs ``shimmy`` (its ``Dict``): the issue's target;
- ``xi`` vs ``+flat``: Shimmy's env under Gymnasium's ``FlattenObservation``, the same ``Box``
  an SB3 ``MlpPolicy`` needs;
- ``xi-dict`` (``flatten_observation=False``) vs ``shimmy``: the same ``Dict``;
- construction (no reset): ``gym.make`` of the id at default and at ``dmc`` Harder physics vs
  ``suite.load(domain, task)``, after one warm-up build of each (dm_control's import, the cached
  model facts), median of 3 builds per round.

There each ratio is the median of the per-round ratios, both sides of a ratio having run in the
same round.

``--envs`` names the ids to measure (default: all); ``--family`` and ``--only`` narrow them.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

import mvc_envs
from mvc_envs.registration import DMC_ENVS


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


def build_seconds(build: Callable[[], Any]) -> float:
    start = time.process_time()
    env = build()
    elapsed = time.process_time() - start
    env.close()
    return elapsed


def make_and_reset(env_id: str) -> gym.Env:
    env = gym.make(env_id)
    env.reset(seed=0)
    return env


def measure(envs: dict[str, gym.Env], builds: dict[str, Callable[[], Any]], actions: np.ndarray,
            rounds: int) -> tuple[dict[str, list[float]], dict[str, list[float]]]:
    """Steps/s of each env and ms of each build (the median of 3) in each round; every env and
    every build takes its turn in every round."""
    speeds: dict[str, list[float]] = {k: [] for k in envs}
    times: dict[str, list[float]] = {k: [] for k in builds}
    for r in range(rounds):
        # Alternate the order from round to round, so a drift in the machine's load (2 shared
        # cores) does not favour whichever env runs first.
        order = list(envs.items()) if r % 2 == 0 else list(envs.items())[::-1]
        for k, env in order:
            speeds[k].append(steps_per_second(env, actions))
        round_ms: dict[str, list[float]] = {k: [] for k in builds}
        for _ in range(3):
            for k, build in builds.items():
                round_ms[k].append(build_seconds(build) * 1e3)
        for k, v in round_ms.items():
            times[k].append(statistics.median(v))
    return speeds, times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--envs", nargs="*", default=list(mvc_envs.ENVS), help="Xi ids (default: all)")
    parser.add_argument("--family", choices=("all", "gym", "dmc"), default="all",
                        help="of those, the Gymnasium MuJoCo ids, the dm_control ids, or both")
    parser.add_argument("--only", default="", help="of those, only the ids that contain this text")
    args = parser.parse_args()
    unknown = [e for e in args.envs if e not in mvc_envs.ENVS]
    if unknown:
        parser.error(f"unknown Xi ids {', '.join(unknown)}; valid: {', '.join(mvc_envs.ENVS)}")
    chosen = [e for e in args.envs if args.only in e]
    dmc_ids = [e for e in chosen if e in DMC_ENVS and args.family != "gym"]
    if dmc_ids:
        dmc_table(dmc_ids, args.steps, args.rounds)
    gym_ids = [e for e in chosen if e not in DMC_ENVS and args.family != "dmc"]
    if gym_ids:
        gym_table(gym_ids, args.steps, args.rounds)


def gym_table(env_ids: list[str], steps: int, rounds: int) -> None:
    """The Gymnasium MuJoCo ids (and the pendulum) beside their reference envs."""
    rows = []
    for base in env_ids:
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
        actions = rng.uniform(space.low, space.high, size=(steps, *space.shape)).astype(np.float32)
        builds = {k: (lambda i=env_id: make_and_reset(i)) for k, env_id in ids.items()}
        speeds, times = measure(envs, builds, actions, rounds)
        med = {k: statistics.median(v) for k, v in speeds.items()}
        bmed = {k: statistics.median(v) for k, v in times.items()}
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


def dmc_table(env_ids: list[str], steps: int, rounds: int) -> None:
    """The dm_control ids beside ``suite.load`` and Shimmy's env of it."""
    import shimmy  # noqa: F401 - registers the dm_control/... ids
    from dm_control import suite
    from gymnasium.wrappers import FlattenObservation

    pairs = {"xi/shimmy": ("xi", "shimmy"), "xi/+flat": ("xi", "+flat"),
             "dict/shimmy": ("xi-dict", "shimmy")}
    print(f"{'env':<28}{'shimmy':>8}{'+flat':>8}{'xi':>8}{'xi-dict':>8}"
          + "".join(f"{name:>12}" for name in pairs)
          + f"{'load ms':>9}{'xi ms':>7}{'ratio':>7}{'harder ms':>10}{'ratio':>7}")
    for base in env_ids:
        shimmy_id = DMC_ENVS[base][1]
        domain, task = shimmy_id.removeprefix("dm_control/").removesuffix("-v0").split("-")
        harder = mvc_envs.variant_id(base, "harder")
        envs = {"shimmy": gym.make(shimmy_id), "+flat": FlattenObservation(gym.make(shimmy_id)),
                "xi": gym.make(base), "xi-dict": gym.make(base, flatten_observation=False)}
        builds = {"load": lambda d=domain, t=task: suite.load(d, t), "xi": lambda b=base: gym.make(b),
                  "harder": lambda h=harder: gym.make(h)}
        space = envs["xi"].action_space
        actions = np.random.default_rng(0).uniform(space.low, space.high, size=(steps, *space.shape))
        for build in builds.values():
            build_seconds(build)  # warm-up
        speeds, times = measure(envs, builds, actions, rounds)
        s = {k: statistics.median(v) for k, v in speeds.items()}
        b = {k: statistics.median(v) for k, v in times.items()}

        def paired(a: str, c: str, values: dict[str, list[float]]) -> float:
            # The median of the per-round ratios: both sides of a ratio ran in the same round.
            return statistics.median(x / y for x, y in zip(values[a], values[c], strict=True))

        print(f"{base:<28}{s['shimmy']:>8.0f}{s['+flat']:>8.0f}{s['xi']:>8.0f}{s['xi-dict']:>8.0f}"
              + "".join(f"{paired(a, c, speeds):>12.3f}" for a, c in pairs.values())
              + f"{b['load']:>9.1f}{b['xi']:>7.1f}{paired('xi', 'load', times):>7.2f}"
              f"{b['harder']:>10.1f}{paired('harder', 'load', times):>7.2f}")
    print()


if __name__ == "__main__":
    main()
