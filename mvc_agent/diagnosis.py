"""Where does a trained MVC agent fail? Three measurements on a checkpoint and its env.

- **Model**: one-step errors of f_T, f_R and f_D on held-out transitions (greedy episodes the
  agent never trained on). Each state dimension's RMSE is divided by the std of that dimension's
  true change, so 1.0 means "no better than predicting the mean change", whatever the units; a
  dimension whose true change is constant (a target that never moves) gets its RMSE in its own
  units instead, and stays out of the mean.
- **Value**: f_V at the visited states against their discounted Monte Carlo returns. Returns of
  truncated episodes are completed with gamma^(T-t) f_V(s_T), as TD does; `tail` reports how
  much of the return that completion weighs on average.
- **Planner**: at visited states, MuJoCo's state is saved and restored to score the planner's
  action and N random actions under the true simulator, Q(s, a) = r + gamma (1 - done) f_V(s').
  Regret is the best candidate's Q minus that of the planner's choice; optimism is the model's
  J(s, a*) minus Q(s, a*) (how much the planner believes the model over the simulator; J without
  the disagreement cost, which is no belief of the model's), and the search gap the best
  candidate's objective minus the choice's, in the planner's own objective. With an ensemble
  f_T it also reports the members' disagreement u at the choice and at the random candidates.

`diagnose(model, env)` returns every figure as a dict; `benchmarks/diagnose.py RUN` prints it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import gymnasium as gym
import mujoco
import numpy as np
import torch

from mvc_agent.agent import MVCAgent
from mvc_agent.planner import objective

CONSTANT_SPREAD = 1e-6
"""A true change with at most this std over the held-out transitions counts as constant."""
STATE_SPEC = mujoco.mjtState.mjSTATE_INTEGRATION
"""Everything MuJoCo needs to integrate on exactly, warm start included."""


@dataclass
class Episode:
    """One greedy episode: per step the observation, normalised action, reward, next observation,
    termination, and MuJoCo's state before the step."""

    obs: list[np.ndarray] = field(default_factory=list)
    action: list[np.ndarray] = field(default_factory=list)
    reward: list[float] = field(default_factory=list)
    next_obs: list[np.ndarray] = field(default_factory=list)
    terminated: bool = False
    sim_states: list[np.ndarray] = field(default_factory=list)


def sim_state(env: gym.Env) -> np.ndarray:
    """MuJoCo's integration state of a MuJoCo-based env."""
    u = env.unwrapped
    state = np.empty(mujoco.mj_stateSize(u.model, STATE_SPEC))
    mujoco.mj_getState(u.model, u.data, state, STATE_SPEC)
    return state


def restore(env: gym.Env, state: np.ndarray) -> None:
    """Put a MuJoCo-based env back into a state `sim_state` returned."""
    u = env.unwrapped
    mujoco.mj_setState(u.model, u.data, state, STATE_SPEC)


def greedy_episodes(agent: MVCAgent, env: gym.Env, episodes: int, seed: int) -> list[Episode]:
    """`episodes` noise-free episodes with their MuJoCo states, on seeds of their own."""
    generator = torch.Generator().manual_seed(seed)
    out = []
    for i in range(episodes):
        obs, _ = env.reset(seed=seed + i)
        episode, done = Episode(), False
        while not done:
            episode.sim_states.append(sim_state(env))
            action = agent.plan(obs[None], generator)[0].cpu()
            next_obs, reward, terminated, truncated, _ = env.step(agent.to_env_action(action))
            episode.obs.append(obs)
            episode.action.append(action.numpy())
            episode.reward.append(float(reward))
            episode.next_obs.append(next_obs)
            obs, done = next_obs, terminated or truncated
            episode.terminated = bool(terminated)
        out.append(episode)
    return out


def _tensor(rows: list) -> torch.Tensor:
    return torch.as_tensor(np.asarray(rows), dtype=torch.float32)


@torch.no_grad()
def model_errors(agent: MVCAgent, episodes: list[Episode]) -> dict:
    """Normalised one-step RMSE of f_T per state dimension and of f_R; f_D's accuracy."""
    obs = _tensor([o for e in episodes for o in e.obs])
    action = _tensor([a for e in episodes for a in e.action])
    delta = _tensor([o for e in episodes for o in e.next_obs]) - obs
    reward = _tensor([r for e in episodes for r in e.reward])
    done = torch.zeros(len(obs))
    ends = np.cumsum([len(e.obs) for e in episodes]) - 1
    done[[int(i) for i, e in zip(ends, episodes, strict=True) if e.terminated]] = 1.0
    nets = agent.nets

    def rmse_and_spread(pred: torch.Tensor, true: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return (pred - true).square().mean(0).sqrt(), true.std(0, unbiased=False)

    rmse, spread = rmse_and_spread(nets.change(obs, action), delta)
    # A dimension whose true change is constant (Reacher's target position never moves) has no
    # spread to normalise by: its RMSE is reported in its own units, outside the mean.
    constant = spread <= CONSTANT_SPREAD
    transition = rmse / spread.clamp_min(CONSTANT_SPREAD)
    reward_rmse, reward_spread = rmse_and_spread(nets.reward(obs, action)[:, 0], reward)
    p_done = torch.sigmoid(nets.termination(obs, action)[:, 0])
    return {
        "transitions": len(obs),
        "transition_nrmse": [None if c else float(e) for c, e in zip(constant, transition, strict=True)],
        "transition_nrmse_mean": float(transition[~constant].mean()) if (~constant).any() else None,
        "transition_constant_rmse": {int(i): float(rmse[i]) for i in torch.nonzero(constant)[:, 0]},
        "reward_nrmse": float(reward_rmse / reward_spread.clamp_min(CONSTANT_SPREAD)),
        # f_D is neither trained nor read before Eq. 10's gate is on: no accuracy to report.
        "termination_accuracy": (None if agent.gate is None
                                 else float(((p_done > 0.5).float() == done).float().mean())),
        "terminations": int(done.sum()),
    }


@torch.no_grad()
def value_errors(agent: MVCAgent, episodes: list[Episode], gamma: float) -> dict:
    """f_V against discounted returns of the episodes (truncations completed by f_V)."""
    values, returns, tails = [], [], []
    for e in episodes:
        v = agent.nets.value(_tensor(e.obs))[:, 0].numpy()
        last = 0.0 if e.terminated else float(agent.nets.value(_tensor(e.next_obs[-1:]))[0, 0])
        g, weight = last, 1.0
        g_rows, w_rows = [], []
        for r in reversed(e.reward):
            g, weight = r + gamma * g, gamma * weight
            g_rows.append(g)
            w_rows.append(0.0 if e.terminated else weight)
        values += list(v)
        returns += g_rows[::-1]
        tails += w_rows[::-1]
    values, returns = np.asarray(values), np.asarray(returns)
    error = values - returns
    return {
        "states": len(values),
        "mean_return": float(returns.mean()),
        "bias": float(error.mean()),
        "rmse": float(np.sqrt((error**2).mean())),
        "relative_rmse": float(np.sqrt((error**2).mean()) / max(returns.std(), 1e-8)),
        "correlation": (float(np.corrcoef(values, returns)[0, 1])
                        if returns.std() > 0 and values.std() > 0 else float("nan")),
        "tail": float(np.mean(tails)),
    }


@torch.no_grad()
def planner_regret(agent: MVCAgent, env: gym.Env, episodes: list[Episode], states: int,
                   candidates: int, seed: int) -> dict:
    """Regret and optimism of the planner's choices at `states` visited states (spread evenly)."""
    rng = np.random.default_rng(seed)
    flat = [(e, t) for e in episodes for t in range(len(e.obs))]
    picks = [flat[i] for i in np.linspace(0, len(flat) - 1, min(states, len(flat))).astype(int)]
    gamma, gate = agent.config.gamma, agent.gate
    regrets, spreads, ranks, optimism, search_gap, u_chosen, u_random = [], [], [], [], [], [], []
    cost = agent.config.planner_action_cost, agent.config.disagreement_cost
    for e, t in picks:
        obs = _tensor(e.obs[t])[None]
        chosen = _tensor(e.action[t])[None]
        actions = torch.cat([chosen, _tensor(rng.uniform(-1, 1, (candidates, agent.act_dim)))])
        q = np.empty(len(actions))
        for i, a in enumerate(actions):
            restore(env, e.sim_states[t])
            next_obs, reward, terminated, _, _ = env.unwrapped.step(agent.to_env_action(a))
            bootstrap = 0.0 if terminated else float(agent.nets.value(_tensor(next_obs)[None])[0, 0])
            q[i] = reward + gamma * bootstrap
        belief = objective(agent.nets, obs, actions, gamma, gate, cost[0]).numpy()
        j = objective(agent.nets, obs, actions, gamma, gate, *cost).numpy() if cost[1] else belief
        u = agent.nets.disagreement(obs, actions).numpy()
        regrets.append(q.max() - q[0])
        spreads.append(q.std())
        ranks.append(float((q[1:] > q[0]).mean()))
        optimism.append(belief[0] - q[0])
        search_gap.append(j.max() - j[0])
        u_chosen.append(u[0])
        u_random.append(u[1:].mean())
    regrets, spreads = np.asarray(regrets), np.asarray(spreads)
    return {
        "states": len(picks),
        "candidates": candidates,
        "regret": float(regrets.mean()),
        "regret_over_spread": float(np.mean(regrets / np.maximum(spreads, 1e-8))),
        "share_beaten": float(np.mean(ranks)),
        "optimism": float(np.mean(optimism)),
        "search_gap": float(np.mean(search_gap)),
        **({"disagreement_chosen": float(np.mean(u_chosen)),
            "disagreement_random": float(np.mean(u_random))}
           if len(agent.nets.transition_names) > 1 else {}),
    }


def diagnose(agent: MVCAgent, env: gym.Env, episodes: int = 3, states: int = 50,
             candidates: int = 64, seed: int = 12345) -> dict:
    """All three measurements on `episodes` fresh greedy episodes of `env`."""
    runs = greedy_episodes(agent, env, episodes, seed)
    return {
        "returns": [float(sum(e.reward)) for e in runs],
        "model": model_errors(agent, runs),
        "value": value_errors(agent, runs, agent.config.gamma),
        "planner": planner_regret(agent, env, runs, states, candidates, seed),
    }
