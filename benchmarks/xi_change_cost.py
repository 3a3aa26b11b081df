"""What a change of physics costs: a recompile against a live edit of the model, side by side.

    python benchmarks/xi_change_cost.py [--calls 200] [--rounds 5] [--envs HalfCheetahXi-v0 ...]

Per env, two requests that differ only in live-editable values are applied in turn, in
interleaved rounds (medians of the per-call time over rounds):

- ``recompile``: ``env.unwrapped.set_xi(request)``, what ``RandomizedXi`` did at every reset
  before live edits: the spec is edited and compiled, the xi read back, a new ``MjData`` made;
- ``live g/d/f``: ``env.unwrapped.update_xi(request)`` changing gravity, the damping of every
  robot joint and the friction of every geom in place (what ``ScheduledXi`` does within an
  episode, and ``RandomizedXi`` at reset);
- ``live mass``: the same for the total mass, which also runs ``mj_setConst``.

Ratios are live / recompile (target: at most 0.01).
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym

import mvc_envs

DEFAULT_ENVS = ["PendulumXi-v0", "HalfCheetahXi-v0", "HopperXi-v0", "AntXi-v0", "HumanoidXi-v0"]


def requests(env: gym.Env, kind: str) -> list[dict]:
    """Two requests of the same structure, with different values."""
    params = env.unwrapped.physics.params
    default = env.unwrapped.default_xi
    if kind == "mass":
        total = sum(default["mass"].values())
        return [{"mass": total * 1.2}, {"mass": total * 0.8}]
    out = []
    for f in (1.2, 0.8):
        request = {"gravity": default["gravity"] * f if default["gravity"] else -f}
        request["damping"] = f
        if "friction" in params:
            request["friction"] = f
        out.append(request)
    return out


def per_call(apply, reqs: list[dict], calls: int) -> float:
    start = time.perf_counter()
    for i in range(calls):
        apply(reqs[i % 2])
    return (time.perf_counter() - start) / calls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--envs", nargs="*", default=DEFAULT_ENVS)
    args = parser.parse_args()
    print(f"{'env':<24}{'recompile us':>14}{'live g/d/f us':>15}{'ratio':>9}"
          f"{'live mass us':>14}{'ratio':>9}")
    for env_id in args.envs:
        assert env_id in mvc_envs.ENVS, env_id
        timings: dict[str, list[float]] = {"recompile": [], "live": [], "mass": []}
        envs = {k: gym.make(env_id) for k in timings}
        reqs = {"recompile": requests(envs["recompile"], "live"),
                "live": requests(envs["live"], "live"), "mass": requests(envs["mass"], "mass")}
        for k in ("live", "mass"):
            envs[k].unwrapped.set_xi(reqs[k][0])  # built once with the structure; then live
            assert envs[k].unwrapped.update_xi(reqs[k][1])
        for _ in range(args.rounds):
            timings["recompile"].append(
                per_call(envs["recompile"].unwrapped.set_xi, reqs["recompile"], max(args.calls // 10, 2)))
            for k in ("live", "mass"):
                timings[k].append(per_call(envs[k].unwrapped.update_xi, reqs[k], args.calls))
        med = {k: statistics.median(v) * 1e6 for k, v in timings.items()}
        print(f"{env_id:<24}{med['recompile']:>14.1f}{med['live']:>15.1f}"
              f"{med['live'] / med['recompile']:>9.4f}{med['mass']:>14.1f}"
              f"{med['mass'] / med['recompile']:>9.4f}")


if __name__ == "__main__":
    main()
