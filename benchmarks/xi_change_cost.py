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
- ``live mass``: the same for the total mass, which also runs ``mj_setConst``;
- ``setConst``: ``mj_setConst`` alone on that model, the floor of a live mass change.

``--python-invweight`` also times the cheapest Python replacement of ``mj_setConst`` for one of the
fields a mass change moves, ``body_invweight0`` alone: ``mj_comPos``, ``mj_makeM``, ``mj_factorM``,
one ``mj_solveM`` for M^-1, one ``mj_jacBodyCom`` per body and a matrix product (it prints how far
the result is from ``mj_setConst``'s). If that alone costs more than ``mj_setConst``, no Python
path that recomputes only what a mass moves can beat it.

And per reset of a randomised env (a new gravity and damping at every reset):

- ``reset recompile``: ``set_xi`` then ``env.reset()``, what a ``RandomizedXi`` reset cost before;
- ``reset live``: ``RandomizedXi(env, {"gravity": Uniform(..), "damping": Uniform(..)}).reset()``,
  which now edits the live model (the draws, the merge and the env's own reset included).

Ratios are live / recompile (target for a change: at most 0.01).
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import mujoco
import numpy as np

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


def per_call(apply, reqs: list[dict], calls: int) -> float:
    # CPU time of this process: the other users of a shared machine do not count.
    start = time.process_time()
    for i in range(calls):
        apply(reqs[i % 2])
    return (time.process_time() - start) / calls


def python_invweight(model: mujoco.MjModel):
    """A function recomputing ``body_invweight0`` (nbody, 2) as ``mj_setConst`` does, in Python:
    at qpos0, the mean translational and rotational diagonal of J M^-1 J^T at each body's com."""
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    mujoco.mj_kinematics(model, data)  # positions do not depend on mass: once
    nv, nbody = model.nv, model.nbody
    eye, minv = np.eye(nv), np.zeros((nv, nv))
    jac = np.zeros((nbody, 6, nv))
    rows = jac.reshape(nbody * 6, nv)
    product = np.zeros_like(rows)

    def invweight() -> np.ndarray:
        mujoco.mj_comPos(model, data)
        mujoco.mj_makeM(model, data)
        mujoco.mj_factorM(model, data)
        mujoco.mj_solveM(model, data, minv, eye)
        for body in range(1, nbody):
            mujoco.mj_jacBodyCom(model, data, jac[body, :3], jac[body, 3:], body)
        np.matmul(rows, minv, out=product)
        np.multiply(product, rows, out=product)
        return product.sum(axis=1).reshape(nbody, 2, 3).sum(axis=2) / 3

    return invweight


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--envs", nargs="*", default=DEFAULT_ENVS)
    parser.add_argument("--python-invweight", action="store_true",
                        help="also time body_invweight0 recomputed in Python (see above)")
    args = parser.parse_args()
    print(f"{'env':<24}{'recompile us':>14}{'live g/d/f us':>15}{'ratio':>9}"
          f"{'live mass us':>14}{'ratio':>9}{'setConst us':>13}"
          f"{'reset recompile us':>20}{'reset live us':>15}"
          f"{'ratio':>9}" + (f"{'py invweight us':>17}{'rel. error':>12}" if args.python_invweight
                               else ""))
    for env_id in args.envs:
        assert env_id in mvc_envs.ENVS, env_id
        timings: dict[str, list[float]] = {"recompile": [], "live": [], "mass": [], "setConst": [],
                                           "reset recompile": [], "reset live": []}
        envs = {k: gym.make(env_id) for k in ("recompile", "live", "mass")}
        reqs = {"recompile": requests(envs["recompile"], "live"),
                "live": requests(envs["live"], "live"), "mass": requests(envs["mass"], "mass")}
        for k in ("live", "mass"):
            envs[k].unwrapped.set_xi(reqs[k][0])  # built once with the structure; then live
            assert envs[k].unwrapped.update_xi(reqs[k][1])
        g = envs["live"].unwrapped.default_xi["gravity"] or -1.0
        randomized = RandomizedXi(gym.make(env_id), {"gravity": Uniform(1.5 * g, 0.5 * g),
                                                     "damping": Uniform(0.5, 1.5)})
        randomized.reset(seed=0)
        plain = gym.make(env_id)

        def rebuild_and_reset(request: dict, env: gym.Env = plain) -> None:
            env.unwrapped.set_xi(request)
            env.reset()

        if args.python_invweight:
            timings["py invweight"] = []
            mass_model = envs["mass"].unwrapped.model
            invweight = python_invweight(mass_model)
            error = float(np.abs(invweight()[1:] - mass_model.body_invweight0[1:]).max()
                          / np.abs(mass_model.body_invweight0[1:]).max())
        few = max(args.calls // 10, 2)
        for _ in range(args.rounds):
            timings["recompile"].append(per_call(envs["recompile"].unwrapped.set_xi, reqs["recompile"], few))
            for k in ("live", "mass"):
                timings[k].append(per_call(envs[k].unwrapped.update_xi, reqs[k], args.calls))
            mass_env = envs["mass"].unwrapped
            timings["setConst"].append(per_call(
                lambda _, u=mass_env: mujoco.mj_setConst(u.model, u._editor.scratch), reqs["mass"],
                args.calls))
            if args.python_invweight:
                timings["py invweight"].append(per_call(lambda _, f=invweight: f(), reqs["mass"],
                                                                args.calls))
            timings["reset recompile"].append(per_call(rebuild_and_reset, reqs["recompile"], few))
            timings["reset live"].append(
                per_call(lambda _, env=randomized: env.reset(), reqs["live"], args.calls))
        med = {k: statistics.median(v) * 1e6 for k, v in timings.items()}
        print(f"{env_id:<24}{med['recompile']:>14.1f}{med['live']:>15.1f}"
              f"{med['live'] / med['recompile']:>9.4f}{med['mass']:>14.1f}"
              f"{med['mass'] / med['recompile']:>9.4f}{med['setConst']:>13.1f}"
              f"{med['reset recompile']:>20.1f}"
              f"{med['reset live']:>15.1f}{med['reset live'] / med['reset recompile']:>9.4f}"
              + (f"{med['py invweight']:>17.1f}{error:>12.1e}" if args.python_invweight else ""))


if __name__ == "__main__":
    main()
