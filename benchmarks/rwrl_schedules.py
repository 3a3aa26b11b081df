"""RWRL's own scheduler code against ``ScheduledXi(timing="rwrl")``, on matched random draws.

RWRL's ``LoggingEnv.reset`` moves its perturbation on (``Base._generate_parameter``) at every
reset whose count is a multiple of ``period``; this runs that code for real, on RWRL's cartpole
with ``perturb_spec`` on the pole's mass, for each of its eight schedulers, and records
``_perturb_cur`` after each reset. The draws are matched: RWRL's ``np.random.normal`` and
``np.random.uniform`` are replaced for the run by ``Replay``, which hands out the same fixed
standard-normal and unit-uniform numbers, in order, that ``ours`` gives this package's
``ScheduledXi`` as its generator. The draws RWRL makes and discards (a normal draw before every
``uniform`` or ``constant`` update) take a normal number this package does not use, so each kind
of draw is a stream of its own: the k-th normal draw and the k-th uniform draw are the same
numbers on both sides.

    git clone https://github.com/google-research/realworldrl_suite /tmp/rwrl
    pip install six    # RWRL's one dependency that this package's stack lacks
    PYTHONPATH=/tmp/rwrl .venv/bin/python benchmarks/rwrl_schedules.py \\
        --source google-research/realworldrl_suite@be7a51c --write docs/data/rwrl_schedules.json

prints, per scheduler and period, RWRL's values and this package's, and writes RWRL's to the
file, which ``tests/test_challenges.py`` pins this package against (CI has no RWRL). Seven rules
agree to the last bit; ``saw_wave`` differs on purpose (``Schedule``'s docstring says how).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

RULES = ("constant", "random_walk", "drift_pos", "drift_neg", "cyclic_pos", "cyclic_neg",
         "uniform", "saw_wave")
PERIODS = (1, 3)
EPISODES = 12
SPEC = {"start": 1.0, "min": 0.5, "max": 2.0, "std": 0.3}
"""The schedules' range (RWRL's ``perturb_spec`` keys), as pole masses in RWRL's cartpole and as
the PendulumXi's ``mass`` here."""


class Replay:
    """Fixed draws in place of a generator: the k-th ``normal`` is ``loc + scale * z[k]``, the
    k-th ``uniform`` is ``low + (high - low) * u[k]``, as numpy's own are built."""

    def __init__(self, n: int = 256) -> None:
        self.z = np.random.default_rng(2026).standard_normal(n)
        self.u = np.random.default_rng(2027).random(n)
        self.normals = self.uniforms = 0

    def normal(self, loc: float = 0.0, scale: float = 1.0, size: None = None) -> float:
        assert size is None
        self.normals += 1
        return loc + scale * float(self.z[self.normals - 1])

    def uniform(self, low: float = 0.0, high: float = 1.0, size: None = None) -> float:
        assert size is None
        self.uniforms += 1
        return low + (high - low) * float(self.u[self.uniforms - 1])


def rwrl(rule: str, period: int, episodes: int = EPISODES) -> list[float]:
    """RWRL's ``_perturb_cur`` after each of ``episodes`` resets of its cartpole."""
    import realworldrl_suite.environments as suite

    spec = {"enable": True, "period": period, "param": "pole_mass", "scheduler": rule, **SPEC}
    env = suite.load(domain_name="cartpole", task_name="realworld_swingup", perturb_spec=spec)
    replay, saved = Replay(), (np.random.normal, np.random.uniform)
    np.random.normal, np.random.uniform = replay.normal, replay.uniform
    try:
        out = []
        for _ in range(episodes):
            env.reset()
            out.append(float(env._task._perturb_cur))
    finally:
        np.random.normal, np.random.uniform = saved
    return out


def ours(rule: str, period: int, episodes: int = EPISODES, timing: str = "rwrl") -> list[float]:
    """``ScheduledXi(timing=timing)``'s ``mass`` in each of ``episodes`` episodes, drawing from
    ``Replay``: the first reset unseeded, as RWRL's."""
    import gymnasium as gym

    import mvc_envs  # noqa: F401  (registers the ids)
    from mvc_envs.wrappers import Schedule, ScheduledXi

    schedule = Schedule(rule, SPEC["start"], SPEC["min"], SPEC["max"], std=SPEC["std"])
    env = ScheduledXi(gym.make("PendulumXi-v0"), {"mass": schedule}, period=period, timing=timing)
    env._rng = Replay()
    return [float(env.reset()[1]["xi"]["mass"]) for _ in range(episodes)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", type=Path, help="Write RWRL's sequences to this JSON file.")
    parser.add_argument("--source", default="google-research/realworldrl_suite",
                        help="What RWRL's checkout is (recorded), e.g. its repository@commit.")
    args = parser.parse_args()
    try:
        import realworldrl_suite.environments  # noqa: F401
    except ImportError as err:
        parser.error(f"RWRL is not importable ({err}): clone "
                     "https://github.com/google-research/realworldrl_suite, pip install six, and "
                     "put the clone on PYTHONPATH")
    data = {"source": args.source, "spec": SPEC, "episodes": EPISODES, "sequences": {}}
    for period in PERIODS:
        for rule in RULES:
            theirs, mine = rwrl(rule, period), ours(rule, period)
            data["sequences"][f"{rule}/{period}"] = theirs
            same = "identical" if theirs == mine else "DIFFERENT"
            print(f"{rule:>11} period {period}: {same}\n    RWRL {[round(v, 4) for v in theirs]}\n"
                  f"    ours {[round(v, 4) for v in mine]}")
    if args.write:  # one line per sequence
        lines = ",\n".join(f"  {json.dumps(k)}: {json.dumps(v)}" for k, v in data.pop("sequences").items())
        head = json.dumps(data)[:-1]
        args.write.write_text(f'{head}, "sequences": {{\n{lines}\n}}}}\n')


if __name__ == "__main__":
    main()
