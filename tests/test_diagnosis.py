"""The diagnosis: exact simulator restore, Monte Carlo value targets, and regret on the true
simulator, each against a hand computation."""

import gymnasium as gym
import numpy as np
import pytest
import torch

import mvc_envs  # noqa: F401 - registers the Xi ids
from mvc_agent import MVCConfig
from mvc_agent.agent import MVCAgent
from mvc_agent.diagnosis import (
    Episode,
    diagnose,
    greedy_episodes,
    model_errors,
    planner_regret,
    restore,
    value_errors,
)
from mvc_agent.networks import linear_layers

torch.set_num_threads(1)

TINY = MVCConfig(transition_hidden=[16], reward_hidden=[16], termination_hidden=[16],
                 value_hidden=[16], planner_starts=8)


def agent_for(env: gym.Env) -> MVCAgent:
    return MVCAgent(env.observation_space, env.action_space, TINY, seed=0)


def constant_value(agent: MVCAgent, c: float) -> None:
    with torch.no_grad():
        for p in agent.nets.value.parameters():
            p.zero_()
        linear_layers(agent.nets.value)[-1].bias.fill_(c)


def test_a_restored_state_steps_to_the_recorded_transition_exactly():
    env = gym.make("HalfCheetahXi-v0", max_episode_steps=40)
    agent = agent_for(env)
    (episode,) = greedy_episodes(agent, env, 1, seed=3)
    assert len(episode.obs) == 40 and not episode.terminated
    for t in (0, 17, 39):  # the cheetah is in contact with the floor by then
        restore(env, episode.sim_states[t])
        obs, reward, *_ = env.unwrapped.step(agent.to_env_action(torch.tensor(episode.action[t])))
        assert np.array_equal(obs, episode.next_obs[t]) and reward == episode.reward[t]


@pytest.mark.parametrize("terminated", [False, True])
def test_value_error_is_measured_against_discounted_returns(terminated):
    env = gym.make("PendulumXi-v0")
    agent = agent_for(env)
    constant_value(agent, 4.0)
    zeros = [np.zeros(3, dtype=np.float32)] * 3
    episode = Episode(obs=zeros, action=[np.zeros(1)] * 3, reward=[1.0, 2.0, 3.0], next_obs=zeros,
                      terminated=terminated)
    gamma = 0.5
    tail = 0.0 if terminated else 4.0
    g2 = 3 + gamma * tail
    g1 = 2 + gamma * g2
    g0 = 1 + gamma * g1
    out = value_errors(agent, [episode], gamma)
    assert out["mean_return"] == pytest.approx((g0 + g1 + g2) / 3)
    assert out["bias"] == pytest.approx(4.0 - (g0 + g1 + g2) / 3)
    assert out["tail"] == pytest.approx(0.0 if terminated else (gamma**3 + gamma**2 + gamma) / 3)


def test_model_errors_leave_a_dimension_that_never_changes_out_of_the_normalised_mean():
    """f_T predicts a change of 0.5 in a dimension that never changes (as Reacher's target
    position) and 0 in the two that do; f_R predicts 0. By hand: per dimension RMSE over the
    population std of the true change, the constant one's RMSE in its units."""
    env = gym.make("PendulumXi-v0")
    agent = agent_for(env)
    with torch.no_grad():
        for p in [*agent.nets.transition.parameters(), *agent.nets.reward.parameters()]:
            p.zero_()
        linear_layers(agent.nets.transition.net)[-1].bias.copy_(torch.tensor([0.0, 0.0, 0.5]))
    start = np.array([0.0, 0.0, 2.0], dtype=np.float32)
    ends = [np.array(x, dtype=np.float32) for x in ([1, 0, 2], [-1, 2, 2], [3, 4, 2])]
    episode = Episode(obs=[start] * 3, action=[np.zeros(1)] * 3, reward=[1.0, 2.0, 3.0],
                      next_obs=ends, terminated=False)
    out = model_errors(agent, [episode])
    # changes: [1, -1, 3] (std sqrt(8/3)) and [0, 2, 4] (std sqrt(8/3)); the third is always 0
    expected = [np.sqrt(11 / 8), np.sqrt(20 / 8)]
    assert out["transition_nrmse"][:2] == pytest.approx(expected, rel=1e-6)
    assert out["transition_nrmse"][2] is None
    assert out["transition_constant_rmse"] == {2: pytest.approx(0.5)}
    assert out["transition_nrmse_mean"] == pytest.approx(np.mean(expected), rel=1e-6)
    assert out["reward_nrmse"] == pytest.approx(np.sqrt(7), rel=1e-6)


def test_regret_on_the_true_simulator_is_the_best_candidates_margin():
    """With f_V = 0, Q(s, a) is Pendulum's reward, in which the torque u costs 0.001 u^2 and
    nothing else depends on a: regret is 0.001 (u_chosen^2 - min over candidates u^2)."""
    env = gym.make("PendulumXi-v0", max_episode_steps=10)
    agent = agent_for(env)
    constant_value(agent, 0.0)
    episodes = greedy_episodes(agent, env, 1, seed=0)
    out = planner_regret(agent, env, episodes, states=4, candidates=16, seed=7)
    rng = np.random.default_rng(7)
    expected, beaten = [], []
    for t in np.linspace(0, 9, 4).astype(int):
        u = 2.0 * np.concatenate([[episodes[0].action[t][0]], rng.uniform(-1, 1, 16)])
        expected.append(0.001 * (u[0] ** 2 - np.min(u**2)))
        beaten.append(np.mean(u[1:] ** 2 < u[0] ** 2))  # candidates of higher reward
    assert out["states"] == 4
    assert out["regret"] == pytest.approx(np.mean(expected), rel=1e-3, abs=1e-7)
    assert out["share_beaten"] == pytest.approx(np.mean(beaten))


def test_diagnose_reports_every_measurement_on_held_out_episodes():
    env = gym.make("InvertedPendulumXi-v0")
    agent = agent_for(env)
    out = diagnose(agent, env, episodes=2, states=5, candidates=4)
    assert len(out["returns"]) == 2
    # InvertedPendulum-v5 pays 1 per step but 0 on the step that ends it.
    assert out["model"]["transitions"] == sum(out["returns"]) + 2
    assert len(out["model"]["transition_nrmse"]) == 4
    assert out["model"]["terminations"] == 2  # an untrained agent drops the pole both times
    # The measurements are those of their functions on the same fresh episodes.
    runs = greedy_episodes(agent, env, 2, 12345)
    assert out["returns"] == [float(sum(e.reward)) for e in runs]
    assert out["value"] == value_errors(agent, runs, agent.config.gamma)
    assert out["planner"] == planner_regret(agent, env, runs, 5, 4, 12345)
    assert out["planner"]["states"] == 5


def test_optimism_leaves_the_disagreement_cost_out_and_the_ensembles_spread_is_reported():
    """f_R = 0, f_V = 0 and members that predict constant changes 0.2 apart in the first
    dimension: the model believes J = 0 everywhere, so optimism is minus the true reward of each
    choice, with a disagreement cost or without; u = (0.2 / 2)^2 / 3 at every action."""
    from dataclasses import replace

    env = gym.make("PendulumXi-v0", max_episode_steps=10)
    agent = MVCAgent(env.observation_space, env.action_space,
                     replace(TINY, model_ensemble=2, disagreement_cost=5.0), seed=0)
    constant_value(agent, 0.0)
    with torch.no_grad():
        for net in (*agent.nets.transition_members, agent.nets.reward):
            for p in net.parameters():
                p.zero_()
        linear_layers(agent.nets.transition_1.net)[-1].bias[0] = 0.2
    episodes = greedy_episodes(agent, env, 1, seed=0)
    out = planner_regret(agent, env, episodes, states=4, candidates=16, seed=7)
    picks = np.linspace(0, 9, 4).astype(int)
    assert out["optimism"] == pytest.approx(-np.mean([episodes[0].reward[t] for t in picks]),
                                            rel=1e-6)
    assert out["search_gap"] == pytest.approx(0.0, abs=1e-6)
    assert out["disagreement_chosen"] == pytest.approx(0.01 / 3, rel=1e-5)
    assert out["disagreement_random"] == pytest.approx(0.01 / 3, rel=1e-5)
    assert "disagreement_chosen" not in planner_regret(agent_for(env), env, episodes, 2, 4, 7)
