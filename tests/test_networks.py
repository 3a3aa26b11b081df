"""Networks: Appendix C's shapes and init, model nets fit a linear system, TD finds V* of a chain."""

import gymnasium as gym
import numpy as np
import pytest
import torch
import torch.nn.functional as F
from gymnasium import spaces

import mvc_envs  # noqa: F401 - registers the Xi ids
from mvc_agent import MVC
from mvc_agent.agent import MVCAgent, expectile_loss
from mvc_agent.config import MVCConfig
from mvc_agent.networks import MVCNetworks, affine_ends, folded_layers, linear_layers, mlp, soft_update

torch.set_num_threads(1)


def test_default_networks_have_the_papers_sizes_and_xavier_init():
    nets = MVCNetworks(17, 6, MVCConfig())
    sizes = {name: [layer.out_features for layer in linear_layers(getattr(nets, name).net)]
             for name in ("transition", "reward", "termination")}
    assert sizes == {"transition": [512, 512, 17], "reward": [512, 512, 1],
                     "termination": [512, 512, 1]}
    assert [m.out_features for m in linear_layers(nets.value)] == [256, 256, 128, 128, 1]
    first = linear_layers(nets.transition.net)[0]
    assert first.in_features == 23
    bound = np.sqrt(6.0 / (23 + 512))  # Xavier-uniform
    assert first.weight.abs().max() <= bound and first.weight.abs().max() > 0.9 * bound
    assert all(torch.count_nonzero(m.bias) == 0 for m in linear_layers(nets.value))
    assert all(torch.equal(a, b) for a, b in zip(nets.value.parameters(),
                                                   nets.value_target.parameters(), strict=True))


def test_soft_update_moves_the_target_by_tau():
    source, target = mlp(3, [4], 1), mlp(3, [4], 1)
    before = [p.clone() for p in target.parameters()]
    soft_update(target, source, 0.25)
    for t, b, s in zip(target.parameters(), before, source.parameters(), strict=True):
        assert torch.allclose(t, 0.75 * b + 0.25 * s, atol=1e-7)


def small_agent(obs_dim, act_dim, **overrides) -> MVCAgent:
    config = MVCConfig(transition_hidden=[32, 32], reward_hidden=[32, 32],
                       termination_hidden=[16], value_hidden=[32, 32], buffer_size=4096,
                       **overrides)
    obs_space = spaces.Box(-np.inf, np.inf, (obs_dim,), np.float32)
    act_space = spaces.Box(-1.0, 1.0, (act_dim,), np.float32)
    return MVCAgent(obs_space, act_space, config, seed=0)


def test_transition_and_reward_networks_fit_a_known_linear_system():
    g = torch.Generator().manual_seed(0)
    a_mat = torch.tensor([[0.9, 0.1, 0.0], [-0.2, 0.8, 0.1], [0.0, 0.3, 0.7]])
    b_mat = torch.tensor([[0.5, 0.0], [0.0, -0.4], [0.2, 0.3]])
    c, d = torch.tensor([1.0, -0.5, 0.25]), torch.tensor([0.3, -0.7])

    def data(n):
        s, a = torch.randn((n, 3), generator=g), torch.rand((n, 2), generator=g) * 2 - 1
        return s, a, s @ a_mat.T + a @ b_mat.T, s @ c + a @ d

    agent = small_agent(3, 2, model_lr=3e-3, termination="on")
    s, a, s2, r = data(1024)
    for i in range(1024):
        agent.replay.add(s[i], a[i], float(r[i]), s2[i], False)
    for _ in range(300):
        losses = agent.update_model(agent.replay.sample(128, g))
    assert losses["termination"] < 0.05  # never terminated: P(done) learnt to be ~0
    s, a, s2, r = data(512)
    with torch.no_grad():
        transition_error = ((agent.nets.transition(s, a) - (s2 - s)) ** 2).mean().item()
        reward_error = ((agent.nets.reward(s, a)[:, 0] - r) ** 2).mean().item()
    # Targets have variance ~1; a fit this close means the linear map was learnt.
    assert transition_error < 5e-3 and reward_error < 5e-3


def test_the_termination_network_trains_only_while_the_gate_can_be_on():
    agent = small_agent(3, 2)  # termination: auto, nothing terminated yet
    g = torch.Generator().manual_seed(0)
    for _ in range(64):
        agent.replay.add(torch.randn(3, generator=g), torch.zeros(2), 0.0, torch.zeros(3), False)
    before = [p.clone() for p in agent.nets.termination.parameters()]
    assert set(agent.update_model(agent.replay.sample(32, g))) == {"transition", "reward"}
    assert all(torch.equal(p, q) for p, q in zip(before, agent.nets.termination.parameters(),
                                                 strict=True))
    agent.terminations_seen = 1
    assert "termination" in agent.update_model(agent.replay.sample(32, g))
    assert not torch.equal(before[0], next(agent.nets.termination.parameters()))


def test_td_value_learning_converges_to_v_star_on_a_chain():
    # States 0..4 one-hot; each step moves right; reward 1 on entering state 4, which terminates.
    gamma, n = 0.9, 5
    eye = torch.eye(n)
    agent = small_agent(n, 1, gamma=gamma, value_lr=5e-3, tau=0.1)
    batch = {"obs": eye[:-1], "next_obs": eye[1:], "reward": torch.tensor([0.0, 0.0, 0.0, 1.0]),
             "terminated": torch.tensor([0.0, 0.0, 0.0, 1.0])}
    for _ in range(800):
        agent.update_value(batch)
    v_star = torch.tensor([gamma**3, gamma**2, gamma, 1.0])
    with torch.no_grad():
        v = agent.nets.value(eye[:-1])[:, 0]
    assert torch.allclose(v, v_star, atol=0.02), v


def test_n_step_replay_td_converges_to_the_same_v_star_on_the_chain():
    # The chain above, observed as episodes; 3-step targets from the replay buffer.
    gamma, n = 0.9, 5
    eye = torch.eye(n)
    agent = small_agent(n, 1, gamma=gamma, value_lr=5e-3, tau=0.1, value_td="replay",
                        value_n_step=3, value_batch_size=64, model_train_every=10_000)
    for _ in range(200):
        for i in range(n - 1):
            agent.observe(eye[i].numpy(), np.zeros(1), float(i == n - 2), eye[i + 1].numpy(),
                          i == n - 2)
    v_star = torch.tensor([gamma**3, gamma**2, gamma, 1.0])
    with torch.no_grad():
        v = agent.nets.value(eye[:-1])[:, 0]
    assert torch.allclose(v, v_star, atol=0.02), v


def test_expectile_loss_is_the_mse_at_one_half_and_weighs_the_sides_above_it():
    prediction, target = torch.tensor([1.0, 2.0, 3.0]), torch.tensor([2.0, 0.0, 3.5])
    # u = 1, -2, 0.5: at 0.8 the weights are 1.6, 0.4, 1.6.
    assert torch.equal(expectile_loss(prediction, target, 0.5), F.mse_loss(prediction, target))
    assert expectile_loss(prediction, target, 0.8).item() == pytest.approx(
        (1.6 * 1 + 0.4 * 4 + 1.6 * 0.25) / 3)


@pytest.mark.parametrize("expectile", [0.5, 0.9])
def test_an_upper_expectile_value_leans_toward_the_better_of_two_outcomes(expectile):
    # One state, two stored terminating transitions that return 0 and 1: the tau-expectile of
    # {0, 1} is tau, where tau * (1 - v) = (1 - tau) * v.
    agent = small_agent(2, 1, value_lr=1e-2, value_expectile=expectile)
    obs = torch.zeros(2, 2)
    batch = {"obs": obs, "next_obs": obs, "reward": torch.tensor([0.0, 1.0]),
             "terminated": torch.tensor([1.0, 1.0])}
    for _ in range(600):
        agent.update_value(batch)
    with torch.no_grad():
        assert agent.nets.value(obs[:1])[0, 0].item() == pytest.approx(expectile, abs=0.01)


def test_time_limit_truncation_bootstraps_and_termination_does_not():
    agent = small_agent(2, 1, gamma=0.5, tau=1.0)
    with torch.no_grad():
        for p in agent.nets.value.parameters():
            p.zero_()
        linear_layers(agent.nets.value)[-1].bias.fill_(4.0)
        for p, q in zip(agent.nets.value_target.parameters(), agent.nets.value.parameters(),
                        strict=True):
            p.copy_(q)
    obs = torch.zeros(1, 2)
    # V = 4 everywhere: the TD error is (r + 0.5 * 4 * (1 - done)) - 4.
    truncated = {"obs": obs, "next_obs": obs, "reward": torch.tensor([1.0]),
                 "terminated": torch.tensor([0.0])}
    terminated = dict(truncated, terminated=torch.tensor([1.0]))
    assert agent.update_value(truncated) == 1.0
    with torch.no_grad():
        linear_layers(agent.nets.value)[-1].bias.fill_(4.0)
    agent.nets.value_target.load_state_dict(agent.nets.value.state_dict())
    assert agent.update_value(terminated) == 9.0


def test_folded_layers_compute_the_network_with_its_normalisation():
    torch.manual_seed(0)
    net = mlp(4, [8, 8], 3, normalise_in=True, normalise_out=True)
    into, out = affine_ends(net)
    into.standardise(torch.tensor([1.0, -2.0, 0.5, 3.0]), torch.tensor([0.5, 2.0, 1.0, 4.0]))
    out.destandardise(torch.tensor([10.0, 0.0, -1.0]), torch.tensor([3.0, 0.1, 1.0]))
    x = torch.randn(6, 4)
    h = x
    layers = folded_layers(net)
    for i, (w, b) in enumerate(layers):
        h = h @ w.T + b
        h = h.relu() if i < len(layers) - 1 else h
    assert torch.allclose(h, net(x), atol=1e-5)
    assert torch.allclose(net[0](x), (x - torch.tensor([1.0, -2.0, 0.5, 3.0]))
                          / torch.tensor([0.5, 2.0, 1.0, 4.0]))


def test_normalisation_holds_the_moments_of_the_data_and_leaves_actions_alone():
    config = MVCConfig(transition_hidden=[16], reward_hidden=[16], termination_hidden=[16],
                       value_hidden=[16], planner_starts=8, model_batch_size=16,
                       value_batch_size=16, buffer_size=500, value_td="replay", normalise=True,
                       model_train_every=25)
    model = MVC(gym.make("PendulumXi-v0", max_episode_steps=20), seed=0, config=config)
    model.learn(50)
    replay, nets = model.agent.replay, model.agent.nets
    obs, delta = replay.obs[:50], replay.next_obs[:50] - replay.obs[:50]
    std = obs.std(0, unbiased=False)
    into, out = affine_ends(nets.transition.net)
    assert torch.allclose(into.scale[:3], 1 / std, rtol=1e-5)
    assert torch.allclose(into.shift[:3], -obs.mean(0) / std, rtol=1e-4, atol=1e-6)
    assert torch.equal(into.scale[3:], torch.ones(1)) and torch.equal(into.shift[3:], torch.zeros(1))
    assert torch.allclose(out.scale, delta.std(0, unbiased=False), rtol=1e-5)
    assert torch.allclose(affine_ends(nets.reward.net)[1].shift, replay.reward[:50].mean(), rtol=1e-5)
    for net in (nets.value, nets.value_target, nets.termination.net):
        assert torch.equal(affine_ends(net)[0].scale[:3], into.scale[:3])
    assert affine_ends(nets.termination.net)[1] is None and affine_ends(nets.value)[1] is None


def test_cvi_target_is_the_best_model_backup_over_the_stored_and_random_actions():
    agent = small_agent(3, 2, gamma=0.9, value_td="cvi", cvi_actions=5)
    g = torch.Generator().manual_seed(1)
    with torch.no_grad():  # a target value unlike the online one, so the test sees which is read
        for p in agent.nets.value_target.parameters():
            p.add_(torch.randn(p.shape, generator=g))
    obs, stored = torch.randn(4, 3, generator=g), torch.rand(4, 2, generator=g) * 2 - 1
    draws = torch.Generator().set_state(agent.generator.get_state())
    target = agent.cvi_target(obs, stored)
    random = torch.rand((4, 5, 2), generator=draws) * 2 - 1
    nets = agent.nets
    with torch.no_grad():
        for i in range(4):
            js = []
            for a in [stored[i], *random[i]]:
                next_obs = obs[i] + nets.transition(obs[i], a)
                js.append(nets.reward(obs[i], a)[0] + 0.9 * nets.value_target(next_obs)[0])
            assert torch.isclose(target[i], max(js), atol=1e-6)

    def gated_backup(cost: float) -> tuple[torch.Tensor, torch.Tensor]:
        """The agent's backup and the one computed here, with termination cost ``cost``."""
        agent.config.termination_cost = cost
        draws.set_state(agent.generator.get_state())
        backup = agent.cvi_target(obs, stored)
        random = torch.rand((4, 5, 2), generator=draws) * 2 - 1
        with torch.no_grad():
            a = torch.cat([stored[:, None], random], 1)
            done = torch.sigmoid(nets.termination(obs[:, None], a)[..., 0])
            j = (nets.reward(obs[:, None], a)[..., 0] - cost * done + (1 - done) * 0.9
                 * nets.value_target(obs[:, None] + nets.transition(obs[:, None], a))[..., 0])
        agent.config.termination_cost = 0.0
        return backup, j.max(1).values

    # Once the agent has seen a termination, the model's P(terminated) scales the bootstrap.
    agent.terminations_seen = 1
    assert torch.allclose(*gated_backup(0.0), atol=1e-6)
    # A termination cost c takes c * P(terminated) off each candidate.
    assert torch.allclose(*gated_backup(50.0), atol=1e-5)
    # update_value fits f_V to it, whatever the stored reward and next state say.
    batch = {"obs": obs, "action": stored, "reward": torch.full((4,), 1e3),
             "next_obs": obs + 1e3, "terminated": torch.ones(4)}
    draws.set_state(agent.generator.get_state())
    expected = agent.cvi_target(obs, stored)
    agent.generator.set_state(draws.get_state())
    with torch.no_grad():
        before = nets.value(obs)[:, 0]
    assert np.isclose(agent.update_value(batch), torch.mean((before - expected) ** 2).item(),
                      rtol=1e-5)
