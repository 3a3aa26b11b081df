"""The illustrative MDP of the paper (Sec. 3, Appendix B): why a transferred policy gets stuck.

Five states: the start ``s0``, two intermediate states ``s1`` and ``s2``, and two terminal states,
``goal`` and ``failure`` (value 0). The action is a scalar; the optimal actions lie in [-1, 1].
Two environment parameters ``0 < f1, f2 <= 1`` set the transition rule, which the paper describes
only in words and through Table 1. The rule reconstructed here is::

    s0:  a <= -f1  -> s1        -f1 < a < f2 -> failure        a >= f2 -> s2
    s1:  a <= -f1  -> goal      otherwise    -> failure
    s2:  a >=  f2  -> goal      otherwise    -> failure

    reward: 1 - |a| on entering s1, s2 or goal;  -5 on entering failure;  gamma = 1.

So ``path_1`` (s0 -> s1 -> goal) needs a push of at least ``f1`` to the left twice, ``path_2``
(s0 -> s2 -> goal) a push of at least ``f2`` to the right twice, and the cheapest push is exactly
the threshold: V*(s0) = 2 (1 - min(f1, f2)). With the source (f1, f2) = (0.7, 0.8) and the target
(0.8, 0.7) this gives Table 1 exactly: V* = (0.6, 0.3, 0.2), a* = (-0.7, -0.7, 0.8) and
V* = (0.6, 0.2, 0.3), a* = (0.7, -0.8, 0.7); and the text's a0* = -f1 if f1 < f2 else f2,
a*(s1) = -f1, a*(s2) = f2. Choices the text leaves open, taken so that Table 1 comes out:

- the thresholds belong to the moving side (``a <= -f1``, ``a >= f2``), so the optimum is attained;
- from s1 only a left push reaches the goal and from s2 only a right push (were both directions
  allowed from s1, the target's a*(s1) would be +0.7, not Table 1's -0.8); every other action
  fails;
- gamma = 1: Table 1's V*(s0) = 0.3 + 0.3 is undiscounted;
- actions are not clipped to [-1, 1]: the rule and the reward ``1 - |a|`` apply to any real action,
  so the reward itself keeps actions small (V* and a* are the same either way, since the reward
  only falls beyond |a| = 1). Appendix B mentions no clipping of its Gaussian samples. With
  ``clip_actions=True`` the env clips first; then widening sigma moves mass into the clipped
  tails, which never fail, and REINFORCE drifts to sigma(s0) ~ 1.8, mu(s0) = -1 (mostly +-1
  actions, return < 0) instead of settling near the old path's optimum. Both readings are kept
  so the results can show both.

In the target, the source optimum a0 = -0.7 lies inside the failure interval (-0.8, 0.7): the
nearest way out is back to path_1, and crossing to path_2 means walking the mean through the
whole failure interval. That is the local optimum of Theorem 1 that traps policy gradient.

Two fine-tunings from the source optimum to the target, as in Appendix B:

- :func:`reinforce` -- Gaussian policies N(mu(s), sigma(s)^2) at s0, s1, s2, trained by the
  reward-to-go ("variance-reduced") REINFORCE estimator with plain gradient ascent, step size
  1e-4, mu initialised at the source optimum and sigma at 1;
- :func:`value_iteration` -- continuous value iteration (Definition 1, Eq. 1) with step size
  1e-3 from the source V*, the max over actions solved exactly on the known transition rule.

:func:`transfer_traces` runs both and returns mu(s0) of policy gradient and the greedy action of
value iteration at s0, iteration by iteration (Fig. 2); :func:`write_results` writes the figure
and the traces, :func:`summarise` the figures the results quote, :func:`sensitivity` them for
other batch sizes and clipped actions. ``mvc toy`` and ``benchmarks/toy_transfer.py`` are thin
callers of these.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

S0, S1, S2, GOAL, FAILURE = 0, 1, 2, 3, 4
STATE_NAMES = ("s0", "s1", "s2", "goal", "failure")
DECISION_STATES = (S0, S1, S2)
FAILURE_REWARD = -5.0
GAMMA = 1.0
# Two floats that are equal in exact arithmetic (0.2 + 0.3 vs 0.3 + 0.2) may differ in the last
# bit; ties are decided by a rule, not by rounding.
TIE_TOLERANCE = 1e-9


@dataclass(frozen=True)
class ToyMDP:
    """The five-state MDP with environment parameters ``f1`` (path_1) and ``f2`` (path_2)."""

    f1: float
    f2: float
    clip_actions: bool = False

    def __post_init__(self) -> None:
        for name, value in (("f1", self.f1), ("f2", self.f2)):
            if not (isinstance(value, (int, float)) and 0.0 < value <= 1.0):
                raise ValueError(f"{name} must be a number in (0, 1] (a reachable push), got {value!r}")

    def step(self, state: np.ndarray | int, action: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """Apply ``action`` in decision ``state`` (s0, s1 or s2; arrays broadcast together).

        Returns the next state and the reward, as arrays. With ``clip_actions`` the action is
        clipped to [-1, 1] first.
        """
        state = np.asarray(state)
        action = np.asarray(action, dtype=float)
        if self.clip_actions:
            action = np.clip(action, -1.0, 1.0)
        left = action <= -self.f1
        right = action >= self.f2
        next_state = np.select(
            [
                (state == S0) & left,
                (state == S0) & right,
                (state == S1) & left,
                (state == S2) & right,
            ],
            [S1, S2, GOAL, GOAL],
            default=FAILURE,
        )
        reward = np.where(next_state == FAILURE, FAILURE_REWARD, 1.0 - np.abs(action))
        return next_state, reward

    def regions(self, state: int) -> list[tuple[float, float, int]]:
        """The action intervals ``(low, high, next_state)`` of ``state``, left to right.

        Each interval leads to one next state; together they cover the real line (clipping keeps
        an action on its side of the thresholds, since they lie in (0, 1]).
        """
        inf = math.inf
        if state == S0:
            return [(-inf, -self.f1, S1), (-self.f1, self.f2, FAILURE), (self.f2, inf, S2)]
        if state == S1:
            return [(-inf, -self.f1, GOAL), (-self.f1, inf, FAILURE)]
        if state == S2:
            return [(-inf, self.f2, FAILURE), (self.f2, inf, GOAL)]
        raise ValueError(f"state must be one of s0, s1, s2 (0, 1, 2), got {state!r}")


SOURCE = ToyMDP(f1=0.7, f2=0.8)
TARGET = ToyMDP(f1=0.8, f2=0.7)


def greedy_action(mdp: ToyMDP, values: np.ndarray, state: int) -> tuple[float, float]:
    """Exact ``argmax_a R(s, a) + gamma V(T(s, a))`` and its value, on the known rule.

    Within one action interval the next state is fixed, so the best action there is the one of
    smallest ``|a|`` (the reward is ``1 - |a|``, or a constant on failure). Ties go to the leftmost
    interval, so a tie never favours the new path.
    """
    best_action, best_q = 0.0, -math.inf
    for low, high, next_state in mdp.regions(state):
        action = 0.0 if low <= 0.0 <= high else (low if abs(low) < abs(high) else high)
        reward = FAILURE_REWARD if next_state == FAILURE else 1.0 - abs(action)
        q = reward + GAMMA * float(values[next_state])
        if q > best_q + TIE_TOLERANCE:
            best_action, best_q = action, q
    return best_action, best_q


def bellman_update(mdp: ToyMDP, values: np.ndarray, step_size: float) -> np.ndarray:
    """One sweep of Definition 1: ``V <- (1 - alpha) V + alpha max_a [R + gamma V(T)]``."""
    new = values.copy()
    for state in DECISION_STATES:
        new[state] = (1.0 - step_size) * values[state] + step_size * greedy_action(mdp, values, state)[1]
    return new


def optimal_solution(mdp: ToyMDP) -> tuple[np.ndarray, np.ndarray]:
    """The exact optimal values V* (all five states) and actions a* (s0, s1, s2) of ``mdp``.

    Value iteration with step size 1; the MDP is acyclic, so it reaches the fixed point in as
    many sweeps as the longest path (two).
    """
    values = np.zeros(len(STATE_NAMES))
    for _ in range(len(STATE_NAMES)):
        values = bellman_update(mdp, values, step_size=1.0)
    actions = np.array([greedy_action(mdp, values, state)[0] for state in DECISION_STATES])
    return values, actions


def _normal_cdf(x: float) -> float:
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


def _normal_pdf(x: float) -> float:
    return 0.0 if math.isinf(x) else math.exp(-0.5 * x * x) / math.sqrt(2.0 * math.pi)


def _expected_reward_and_probability(
    mdp: ToyMDP, mu: float, sigma: float, low: float, high: float, next_state: int
) -> tuple[float, float]:
    """E[r 1{a in [low, high]}] and P(a in [low, high]) for a ~ N(mu, sigma^2)."""

    def cdf(x: float) -> float:
        return _normal_cdf((x - mu) / sigma)

    def partial_abs_mean(lo: float, hi: float) -> float:
        # E[|a| 1{lo <= a <= hi}], split at 0 where |a| bends.
        def partial_mean(a: float, b: float) -> float:
            if b <= a:
                return 0.0
            alpha, beta = (a - mu) / sigma, (b - mu) / sigma
            return mu * (cdf(b) - cdf(a)) - sigma * (_normal_pdf(beta) - _normal_pdf(alpha))

        return partial_mean(max(lo, 0.0), hi) - partial_mean(lo, min(hi, 0.0))

    probability = cdf(high) - cdf(low)
    if next_state == FAILURE:
        return FAILURE_REWARD * probability, probability
    if mdp.clip_actions:
        # |clip(a)| = min(|a|, 1): the tails beyond +-1 cost exactly 1.
        inner = partial_abs_mean(max(low, -1.0), min(high, 1.0))
        left_tail = cdf(min(high, -1.0)) - cdf(low) if low < -1.0 else 0.0
        right_tail = cdf(high) - cdf(max(low, 1.0)) if high > 1.0 else 0.0
        abs_mean = inner + left_tail + right_tail
    else:
        abs_mean = partial_abs_mean(low, high)
    return probability - abs_mean, probability


def expected_return(mdp: ToyMDP, mu: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """Exact values ``V_pi(s)`` of the Gaussian policy N(mu(s), sigma(s)^2), for all five states.

    ``J(pi)`` is ``V_pi(s0)``: the quantity REINFORCE ascends, in closed form.
    """
    values = np.zeros(len(STATE_NAMES))
    for state in (S1, S2, S0):  # successors first
        total = 0.0
        for low, high, next_state in mdp.regions(state):
            reward, probability = _expected_reward_and_probability(
                mdp, float(mu[state]), float(sigma[state]), low, high, next_state
            )
            total += reward + GAMMA * probability * values[next_state]
        values[state] = total
    return values


def policy_gradient(
    mdp: ToyMDP, mu: np.ndarray, sigma: np.ndarray, noise: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The reward-to-go REINFORCE estimate of dJ/dmu and dJ/dsigma, for R independent policies.

    ``mu`` and ``sigma`` have shape (R, 3) (states s0, s1, s2); ``noise`` (R, N, 2) holds the
    standard normal draws of N episodes per policy, one per decision (s0, then s1 or s2). Returns
    the two gradients, shape (R, 3), and the mean return per policy, shape (R,).
    """
    runs, episodes = noise.shape[:2]
    rows = np.arange(runs)[:, None]
    mu0, sigma0 = mu[:, :1], sigma[:, :1]
    action0 = mu0 + sigma0 * noise[..., 0]
    middle, reward0 = mdp.step(S0, action0)
    alive = middle != FAILURE
    # Failed episodes take no second decision; their index only keeps the arrays rectangular.
    second = np.where(middle == S2, S2, S1)
    mu1, sigma1 = mu[rows, second], sigma[rows, second]
    action1 = mu1 + sigma1 * noise[..., 1]
    _, reward1 = mdp.step(second, action1)
    reward1 = np.where(alive, reward1, 0.0)
    return_to_go0 = reward0 + GAMMA * reward1
    return_to_go1 = reward1

    # Score functions use the raw sample: the policy is the Gaussian; clipping, if any, is the env's.
    def scores(action, m, s):
        z = (action - m) / s
        return z / s, (z * z - 1.0) / s

    grad_mu = np.zeros_like(mu)
    grad_sigma = np.zeros_like(sigma)
    d_mu0, d_sigma0 = scores(action0, mu0, sigma0)
    grad_mu[:, S0] = np.mean(d_mu0 * return_to_go0, axis=1)
    grad_sigma[:, S0] = np.mean(d_sigma0 * return_to_go0, axis=1)
    d_mu1, d_sigma1 = scores(action1, mu1, sigma1)
    for state in (S1, S2):
        visited = alive & (second == state)
        grad_mu[:, state] = np.sum(np.where(visited, d_mu1 * return_to_go1, 0.0), axis=1) / episodes
        grad_sigma[:, state] = np.sum(np.where(visited, d_sigma1 * return_to_go1, 0.0), axis=1) / episodes
    return grad_mu, grad_sigma, return_to_go0.mean(axis=1)


@dataclass
class PolicyGradientRun:
    """Traces of :func:`reinforce`: parameters at the recorded iterations, one row per seed."""

    seeds: list[int]
    iterations: list[int]
    mu: np.ndarray  # (seeds, recorded iterations, 3)
    sigma: np.ndarray  # (seeds, recorded iterations, 3)
    mean_return: np.ndarray  # (seeds, recorded iterations): sample mean of the batch


@dataclass
class ValueIterationRun:
    """Traces of :func:`value_iteration`: values and greedy actions at the recorded iterations."""

    iterations: list[int]
    values: np.ndarray  # (recorded iterations, 3): V(s0), V(s1), V(s2)
    greedy: np.ndarray  # (recorded iterations, 3): greedy actions at s0, s1, s2


def record_points(iterations: int, every: int, dense: int = 50) -> list[int]:
    """Iterations 0..iterations to record: each of the first ``dense``, then every ``every``-th."""
    points = set(range(min(dense, iterations) + 1)) | set(range(0, iterations + 1, every))
    return sorted(points | {iterations})


def reinforce(
    mdp: ToyMDP,
    mu_init: np.ndarray,
    seeds: list[int],
    iterations: int = 20_000,
    episodes: int = 10,
    step_size: float = 1e-4,
    sigma_init: float = 1.0,
    sigma_min: float = 0.01,
    record_every: int = 100,
) -> PolicyGradientRun:
    """Fine-tune Gaussian policies on ``mdp`` with REINFORCE, one independent run per seed.

    Each iteration samples ``episodes`` episodes per run and takes one plain gradient-ascent step
    of ``step_size`` on mu(s) and sigma(s). After the step mu is projected onto [-1, 1] (where
    the optimal actions are; with clipped actions every mean beyond it acts the same, so mu would
    drift without meaning) and sigma is kept above ``sigma_min`` (the score function diverges as
    sigma -> 0). Run ``i``
    draws its noise from ``numpy.random.default_rng(seeds[i])`` only, so it does not depend on
    the other seeds. The seeds run side by side as one batch.
    """
    if iterations < 1 or episodes < 1 or not seeds:
        raise ValueError("reinforce needs iterations >= 1, episodes >= 1 and at least one seed")
    runs = len(seeds)
    mu = np.tile(np.asarray(mu_init, dtype=float), (runs, 1))
    sigma = np.full((runs, 3), float(sigma_init))
    generators = [np.random.default_rng(seed) for seed in seeds]
    recorded = record_points(iterations, record_every)
    record = set(recorded)
    mu_trace, sigma_trace, return_trace = [], [], []
    block = 1_000  # draw noise in blocks: one generator call per seed per block, not per step
    noise = np.empty((0, runs, episodes, 2))
    for iteration in range(iterations + 1):
        if iteration % block == 0:
            noise = np.stack([g.standard_normal((block, episodes, 2)) for g in generators], axis=1)
        grad_mu, grad_sigma, mean_return = policy_gradient(mdp, mu, sigma, noise[iteration % block])
        if iteration in record:
            mu_trace.append(mu.copy())
            sigma_trace.append(sigma.copy())
            return_trace.append(mean_return)
        if iteration == iterations:
            break
        mu = np.clip(mu + step_size * grad_mu, -1.0, 1.0)
        sigma = np.maximum(sigma + step_size * grad_sigma, sigma_min)
    return PolicyGradientRun(
        seeds=list(seeds),
        iterations=recorded,
        mu=np.stack(mu_trace, axis=1),
        sigma=np.stack(sigma_trace, axis=1),
        mean_return=np.stack(return_trace, axis=1),
    )


def value_iteration(
    mdp: ToyMDP,
    values_init: np.ndarray,
    iterations: int = 10_000,
    step_size: float = 1e-3,
    record_every: int = 100,
) -> ValueIterationRun:
    """Continuous value iteration (Definition 1) on ``mdp`` from ``values_init`` (five states).

    Records V and the greedy actions derived from the V of that iteration (before its update).
    """
    if iterations < 1:
        raise ValueError(f"iterations must be >= 1, got {iterations}")
    values = np.asarray(values_init, dtype=float).copy()
    recorded = record_points(iterations, record_every)
    record = set(recorded)
    value_trace, greedy_trace = [], []
    for iteration in range(iterations + 1):
        if iteration in record:
            value_trace.append(values[:3].copy())
            greedy_trace.append([greedy_action(mdp, values, s)[0] for s in DECISION_STATES])
        if iteration == iterations:
            break
        values = bellman_update(mdp, values, step_size)
    return ValueIterationRun(
        iterations=recorded, values=np.array(value_trace), greedy=np.array(greedy_trace)
    )


@dataclass
class TransferTraces:
    """Both fine-tunings from the source optimum to the target, as :func:`transfer_traces` ran them."""

    source: ToyMDP
    target: ToyMDP
    config: dict
    pg: PolicyGradientRun
    vi: ValueIterationRun
    source_optimum: dict = field(default_factory=dict)
    target_optimum: dict = field(default_factory=dict)

    def escaped(self) -> np.ndarray:
        """Per seed: did policy gradient flip mu(s0) to the new path's side (mu(s0) > 0) at the end?"""
        return self.pg.mu[:, -1, S0] > 0.0

    def vi_switch_iteration(self) -> int | None:
        """First recorded iteration from which VI's greedy action at s0 stays on path_2, or None."""
        on_new_path = self.vi.greedy[:, S0] >= self.target.f2
        for index in range(len(on_new_path)):
            if on_new_path[index:].all():
                return self.vi.iterations[index]
        return None

    def to_dict(self) -> dict:
        """A JSON-serialisable summary: configuration, optima, traces and the escape count."""
        return {
            "source": asdict(self.source),
            "target": asdict(self.target),
            "config": self.config,
            "source_optimum": self.source_optimum,
            "target_optimum": self.target_optimum,
            "pg": {
                "seeds": self.pg.seeds,
                "iterations": self.pg.iterations,
                "mu_s0": np.round(self.pg.mu[:, :, S0], 6).tolist(),
                "sigma_s0": np.round(self.pg.sigma[:, :, S0], 6).tolist(),
                "final_mu": np.round(self.pg.mu[:, -1], 6).tolist(),
                "final_sigma": np.round(self.pg.sigma[:, -1], 6).tolist(),
                "escaped": self.escaped().tolist(),
                "escape_count": int(self.escaped().sum()),
            },
            "vi": {
                "iterations": self.vi.iterations,
                "greedy_s0": np.round(self.vi.greedy[:, S0], 6).tolist(),
                "values": np.round(self.vi.values, 6).tolist(),
                "switch_iteration": self.vi_switch_iteration(),
            },
        }


def _optimum_dict(mdp: ToyMDP) -> dict:
    values, actions = optimal_solution(mdp)
    return {
        "V": dict(zip(STATE_NAMES[:3], np.round(values[:3], 9).tolist(), strict=True)),
        "a": dict(zip(STATE_NAMES[:3], np.round(actions, 9).tolist(), strict=True)),
    }


def transfer_traces(
    seeds: int = 10,
    pg_iterations: int = 20_000,
    vi_iterations: int = 10_000,
    episodes: int = 10,
    pg_step_size: float = 1e-4,
    vi_step_size: float = 1e-3,
    record_every: int = 100,
    source: ToyMDP = SOURCE,
    target: ToyMDP = TARGET,
) -> TransferTraces:
    """Fine-tune from the source optimum to the target by REINFORCE (seeds 0..seeds-1) and by VI.

    Policy gradient starts from mu = a*_source and sigma = 1; value iteration from V*_source
    (Appendix B). VI is deterministic, so it runs once.
    """
    if seeds < 1:
        raise ValueError(f"seeds must be >= 1, got {seeds}")
    source_values, source_actions = optimal_solution(source)
    pg = reinforce(
        target, source_actions, list(range(seeds)), iterations=pg_iterations, episodes=episodes,
        step_size=pg_step_size, record_every=record_every,
    )
    vi = value_iteration(
        target, source_values, iterations=vi_iterations, step_size=vi_step_size,
        record_every=record_every,
    )
    config = {
        "seeds": seeds, "pg_iterations": pg_iterations, "vi_iterations": vi_iterations,
        "episodes_per_iteration": episodes, "pg_step_size": pg_step_size,
        "vi_step_size": vi_step_size, "sigma_init": 1.0, "gamma": GAMMA,
    }
    return TransferTraces(
        source=source, target=target, config=config, pg=pg, vi=vi,
        source_optimum=_optimum_dict(source), target_optimum=_optimum_dict(target),
    )


def plot_traces(traces: TransferTraces, path: Path) -> None:
    """Draw the Fig. 2-style picture: PG's mu(s0) per seed (left), VI's greedy a(s0) (right)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    old, new = traces.source_optimum["a"]["s0"], traces.target_optimum["a"]["s0"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6), constrained_layout=True)
    for row in traces.pg.mu[:, :, S0]:
        left.plot(traces.pg.iterations, row, lw=1, alpha=0.8)
    right_iterations = np.array(traces.vi.iterations)
    shown = right_iterations <= 30
    right.step(right_iterations[shown], traces.vi.greedy[shown, S0], where="post", color="C3")
    for axis, title, xlabel in (
        (left, f"Policy gradient (REINFORCE), {len(traces.pg.seeds)} seeds", "iteration"),
        (right, "Continuous value iteration: greedy action", "iteration"),
    ):
        axis.axhline(old, ls="--", color="grey", lw=1, label=f"source a*(s0) = {old:g}")
        axis.axhline(new, ls=":", color="black", lw=1, label=f"target a*(s0) = {new:g}")
        axis.axhspan(-traces.target.f1, traces.target.f2, color="red", alpha=0.07,
                     label="target failure interval")
        axis.set_ylim(-1.05, 1.05)
        axis.set_title(title, fontsize=10)
        axis.set_xlabel(xlabel)
    left.set_ylabel("mu(s0)")
    right.set_ylabel("argmax_a Q(s0, a)")
    right.legend(fontsize=8, loc="center right")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_results(traces: TransferTraces, out_dir: Path) -> tuple[Path, Path]:
    """Write ``toy_transfer.png`` into ``out_dir`` and ``data/toy_transfer.json`` below it."""
    out_dir = Path(out_dir)
    (out_dir / "data").mkdir(parents=True, exist_ok=True)
    png, data = out_dir / "toy_transfer.png", out_dir / "data" / "toy_transfer.json"
    data.write_text(json.dumps(traces.to_dict(), indent=1) + "\n")
    plot_traces(traces, png)
    return png, data


def summarise(traces: TransferTraces) -> dict:
    """The figures the results quote of one setting: where mu(s0) ends, how often policy gradient
    crossed to the new path, and the exact return of its final policies."""
    mu_s0 = traces.pg.mu[:, :, S0]
    return {
        "episodes_per_iteration": traces.config["episodes_per_iteration"],
        "clip_actions": traces.target.clip_actions,
        "final_mu_s0_mean": round(float(mu_s0[:, -1].mean()), 4),
        "final_mu_s0_min": round(float(mu_s0[:, -1].min()), 4),
        "final_mu_s0_max": round(float(mu_s0[:, -1].max()), 4),
        "final_sigma_s0_mean": round(float(traces.pg.sigma[:, -1, S0].mean()), 4),
        "largest_mu_s0_seen": round(float(mu_s0.max()), 4),
        "final_expected_return_mean": round(float(np.mean([
            expected_return(traces.target, mu, sigma)[S0]
            for mu, sigma in zip(traces.pg.mu[:, -1], traces.pg.sigma[:, -1], strict=True)
        ])), 4),
        "escaped": int(traces.escaped().sum()),
        "seeds": len(traces.pg.seeds),
    }


SENSITIVITY = ((1, False), (100, False), (10, True))
"""The settings :func:`sensitivity` changes from the default: (episodes per iteration, clipped
actions)."""


def sensitivity(seeds: int = 10, settings: tuple[tuple[int, bool], ...] = SENSITIVITY) -> list[dict]:
    """:func:`summarise` of REINFORCE on the same seeds with another batch size or with clipped
    actions (``settings``); VI does not depend on either, so it runs one sweep only."""
    rows = []
    for episodes, clip in settings:
        variant = transfer_traces(
            seeds=seeds, episodes=episodes, vi_iterations=1,
            source=ToyMDP(SOURCE.f1, SOURCE.f2, clip_actions=clip),
            target=ToyMDP(TARGET.f1, TARGET.f2, clip_actions=clip),
        )
        rows.append(summarise(variant))
    return rows
