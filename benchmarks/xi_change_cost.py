"""What a change of physics costs: a recompile against a live edit of the model, side by side.

    python benchmarks/xi_change_cost.py [--calls 200] [--rounds 5] [--envs HalfCheetahXi-v0 ...]

Per env, two requests that differ only in live-editable values are applied in turn, in
interleaved rounds (medians over rounds of the per-call CPU time of this process, which other
load on a shared machine does not inflate):

- ``recompile``: ``env.unwrapped.set_xi(request)``, what ``RandomizedXi`` did at every reset
  before live edits: the spec is edited and compiled, the xi read back, a new ``MjData`` made;
- ``live g/d/f``: ``env.unwrapped.update_xi(request)`` changing gravity, the damping of every
  robot joint and the friction of every geom in place (what ``ScheduledXi`` does within an
  episode, and ``RandomizedXi`` at reset);
- ``live mass``: the same for the total mass: the bodies' masses and inertias scaled, and what
  depends on them recomputed, by ``ScaledMassConstants`` (closed forms in the scale factor) on
  models of ``CLOSED_FORM_MIN_DOFS`` dofs or more, by ``mj_setConst`` on smaller ones;
- ``via setConst``: the same live mass change with ``mj_setConst`` on every model, the path the
  closed forms replace on the bigger ones;
- ``setConst``: ``mj_setConst`` alone on that model, the floor of the ``via setConst`` path.

And per reset of a randomised env (a new gravity and damping at every reset):

- ``reset recompile``: ``set_xi`` then ``env.reset()``, what a ``RandomizedXi`` reset cost before;
- ``reset live``: ``RandomizedXi(env, {"gravity": Uniform(..), "damping": Uniform(..)}).reset()``,
  which now edits the live model (the draws, the merge and the env's own reset included).

Ratios are live / recompile (target for a change: at most 0.01).

A second table times each other live parameter alone (``actuator_strength``, ``stiffness``,
``solref``, ``wind``, ``viscosity``, ``medium_density``, ``friction`` as 3-vectors): its live
edit (``update_xi``) against the recompile of the same request (``set_xi``).
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import mujoco

import mvc_envs
from mvc_envs import RandomizedXi, Uniform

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


NEW_LIVE = ("actuator_strength", "stiffness", "solref", "wind", "viscosity", "medium_density",
            "friction3")


def one_parameter(env: gym.Env, name: str) -> list[dict] | None:
    """Two requests that change one parameter (``friction3``: every geom's friction 3-vector)."""
    params = env.unwrapped.physics.params
    param = "friction" if name == "friction3" else name
    if param not in params:
        return None
    out = []
    for f in (1.2, 0.8):
        if name == "friction3":
            out.append({"friction": [0.5 * f, 0.01 * f, 0.001 * f]})
        elif name == "wind":
            out.append({"wind": [2.0 * f, 0.0, 0.0], "medium_density": 1.2})
        elif name in ("viscosity", "medium_density"):
            out.append({name: f})
        elif name == "solref":
            out.append({"solref": 0.02 * f})
        else:
            out.append({name: f})
    return out


def per_parameter(env_ids: list[str], calls: int, rounds: int) -> None:
    print(f"\n{'env':<24}{'parameter':<20}{'recompile us':>14}{'live us':>10}{'ratio':>9}")
    for env_id in env_ids:
        for name in NEW_LIVE:
            probe = gym.make(env_id)
            reqs = one_parameter(probe, name)
            if reqs is None:
                continue
            live, rebuilt = gym.make(env_id), gym.make(env_id)
            live.unwrapped.set_xi(reqs[0])
            assert live.unwrapped.update_xi(reqs[1]), (env_id, name)
            times = {"recompile": [], "live": []}
            for _ in range(rounds):
                times["recompile"].append(per_call(rebuilt.unwrapped.set_xi, reqs, max(calls // 10, 2)))
                times["live"].append(per_call(live.unwrapped.update_xi, reqs, calls))
            med = {k: statistics.median(v) * 1e6 for k, v in times.items()}
            print(f"{env_id:<24}{name:<20}{med['recompile']:>14.1f}{med['live']:>10.1f}"
                  f"{med['live'] / med['recompile']:>9.4f}")


def per_call(apply, reqs: list[dict], calls: int) -> float:
    # CPU time of this process: the other users of a shared machine do not count.
    start = time.process_time()
    for i in range(calls):
        apply(reqs[i % 2])
    return (time.process_time() - start) / calls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--envs", nargs="*", default=DEFAULT_ENVS)
    args = parser.parse_args()
    print(f"{'env':<24}{'recompile us':>14}{'live g/d/f us':>15}{'ratio':>9}"
          f"{'live mass us':>14}{'ratio':>9}{'via setConst us':>17}{'ratio':>9}{'setConst us':>13}"
          f"{'reset recompile us':>20}{'reset live us':>15}{'ratio':>9}")
    for env_id in args.envs:
        assert env_id in mvc_envs.ENVS, env_id
        timings: dict[str, list[float]] = {"recompile": [], "live": [], "mass": [], "via setConst": [],
                                           "setConst": [], "reset recompile": [], "reset live": []}
        envs = {k: gym.make(env_id) for k in ("recompile", "live", "mass", "via setConst")}
        reqs = {"recompile": requests(envs["recompile"], "live"), "live": requests(envs["live"], "live")}
        reqs["mass"] = reqs["via setConst"] = requests(envs["mass"], "mass")
        for k in ("live", "mass", "via setConst"):
            envs[k].unwrapped.set_xi(reqs[k][0])  # built once with the structure; then live
            assert envs[k].unwrapped.update_xi(reqs[k][1])
        envs["via setConst"].unwrapped._editor.scaled_mass = False  # mj_setConst at every change
        g = envs["live"].unwrapped.default_xi["gravity"] or -1.0
        randomized = RandomizedXi(gym.make(env_id), {"gravity": Uniform(1.5 * g, 0.5 * g),
                                                     "damping": Uniform(0.5, 1.5)})
        randomized.reset(seed=0)
        plain = gym.make(env_id)

        def rebuild_and_reset(request: dict, env: gym.Env = plain) -> None:
            env.unwrapped.set_xi(request)
            env.reset()

        few = max(args.calls // 10, 2)
        for _ in range(args.rounds):
            timings["recompile"].append(per_call(envs["recompile"].unwrapped.set_xi, reqs["recompile"], few))
            for k in ("live", "mass", "via setConst"):
                timings[k].append(per_call(envs[k].unwrapped.update_xi, reqs[k], args.calls))
            mass_env = envs["via setConst"].unwrapped
            timings["setConst"].append(per_call(
                lambda _, u=mass_env: mujoco.mj_setConst(u.model, u._editor.scratch), reqs["mass"],
                args.calls))
            timings["reset recompile"].append(per_call(rebuild_and_reset, reqs["recompile"], few))
            timings["reset live"].append(
                per_call(lambda _, env=randomized: env.reset(), reqs["live"], args.calls))
        med = {k: statistics.median(v) * 1e6 for k, v in timings.items()}
        print(f"{env_id:<24}{med['recompile']:>14.1f}{med['live']:>15.1f}"
              f"{med['live'] / med['recompile']:>9.4f}{med['mass']:>14.1f}"
              f"{med['mass'] / med['recompile']:>9.4f}{med['via setConst']:>17.1f}"
              f"{med['via setConst'] / med['recompile']:>9.4f}{med['setConst']:>13.1f}"
              f"{med['reset recompile']:>20.1f}"
              f"{med['reset live']:>15.1f}{med['reset live'] / med['reset recompile']:>9.4f}")
    per_parameter(args.envs, args.calls, args.rounds)


if __name__ == "__main__":
    main()
