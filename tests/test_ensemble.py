"""An ensemble f_T and the planner's disagreement cost: the members' mean is the model, their
spread is u(s, a), the fast planner differentiates J - lambda * u as autograd does, a cost above
a peak's worth moves the choice off the region where the members disagree, and ensembles train,
save and load like one f_T."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from tent_nets import tent_networks
from tiny_agents import TINY_MVC

import mvc_envs  # noqa: F401 - registers the Xi ids
from mvc_agent import MVC, MVCConfig
from mvc_agent.agent import MVCAgent
from mvc_agent.networks import MVCNetworks, linear_layers
from mvc_agent.planner import Gate, Planner, objective, plan_reference

torch.set_num_threads(1)


def ensemble(seed=0, members=3, normalise=False, width=32, other_hidden=None) -> MVCNetworks:
    """An ensemble of `members` f_T; `other_hidden` gives f_R and f_D other sizes, so that the
    planner stacks them apart from the members."""
    torch.manual_seed(seed)
    other = other_hidden or [width, width]
    config = MVCConfig(transition_hidden=[width, width], reward_hidden=other,
                       termination_hidden=other, value_hidden=[width, width // 2],
                       normalise=normalise, model_ensemble=members)
    nets = MVCNetworks(5, 3, config)
    if normalise:
        g = torch.Generator().manual_seed(seed)

        def moments(n):
            return torch.randn(n, generator=g), torch.rand(n, generator=g) * 2 + 0.1

        nets.set_normalisation(moments(5), moments(5), moments(1))
    return nets


def test_members_come_after_the_five_networks_so_one_member_draws_the_weights_of_old():
    single, triple = ensemble(members=1), ensemble(members=3)
    assert single.transition_names == ("transition",)
    assert triple.transition_names == ("transition", "transition_1", "transition_2")
    assert set(single.state_dict()) == {k for k in triple.state_dict() if "transition_" not in k}
    for name, value in single.state_dict().items():
        assert torch.equal(value, triple.state_dict()[name]), name
    first = [linear_layers(m.net)[0].weight for m in triple.transition_members]
    assert not torch.equal(first[0], first[1]) and not torch.equal(first[1], first[2])


@pytest.mark.parametrize("normalise", [False, True], ids=["raw", "normalised"])
def test_the_change_is_the_members_mean_and_u_their_variance_in_units_of_the_change_std(normalise):
    nets = ensemble(members=3, normalise=normalise)
    obs, a = torch.randn(4, 5), torch.rand(4, 3) * 2 - 1
    preds = torch.stack([m(obs, a) for m in nets.transition_members])
    assert torch.allclose(nets.change(obs, a), preds.mean(0))
    scale = nets.transition.net[-1].scale if normalise else torch.ones(5)
    assert normalise == (not torch.equal(scale, torch.ones(5)))
    by_hand = (((preds - preds.mean(0)) / scale) ** 2).sum(0).div(3).mean(-1)
    assert torch.allclose(nets.disagreement(obs, a), by_hand)
    assert torch.equal(ensemble(members=1).disagreement(obs, a), torch.zeros(4))


@pytest.mark.parametrize("other_hidden", [None, [16]], ids=["one stack", "two stacks"])
@pytest.mark.parametrize("cost", [0.0, 2.5], ids=["no cost", "disagreement cost"])
@pytest.mark.parametrize("normalise", [False, True], ids=["raw", "normalised"])
@pytest.mark.parametrize("gate", [None, Gate(0.5, 0.2)])
def test_hand_written_gradient_of_an_ensemble_equals_autograd(gate, normalise, cost, other_hidden):
    nets = ensemble(1, normalise=normalise, other_hidden=other_hidden)
    obs, a = torch.randn(1, 5), torch.rand(40, 3) * 2 - 1
    planner = Planner(nets, bf16=False, disagreement_cost=cost, action_cost=0.3)
    stacks, value_layers = planner._weights(False, gate is not None)
    firsts = [stack.first(obs) for stack in stacks]
    value, grad = planner._evaluate(stacks, value_layers, firsts, obs, a, 0.9, gate, True)
    a_ref = a.clone().requires_grad_(True)
    j = objective(nets, obs, a_ref, 0.9, gate, 0.3, cost)
    j.sum().backward()
    assert torch.allclose(value, j.detach(), atol=1e-5)
    assert torch.allclose(grad, a_ref.grad, atol=1e-5)
    if cost:
        plain = objective(nets, obs, a, 0.9, gate, 0.3)
        assert torch.allclose(plain - j.detach(), cost * nets.disagreement(obs, a), atol=1e-5)


def test_fast_planner_chooses_the_reference_planners_actions_with_a_disagreement_cost():
    nets = ensemble(2, normalise=True)
    obs = torch.randn(3, 5)
    ref_a, ref_j = plan_reference(nets, obs, 10, 0.99, Gate(), starts=64, disagreement_cost=4.0,
                                  generator=torch.Generator().manual_seed(3))
    fast_a, fast_j = Planner(nets, starts=64, bf16=False, disagreement_cost=4.0).plan(
        obs, 10, 0.99, Gate(), generator=torch.Generator().manual_seed(3))
    assert torch.allclose(fast_a, ref_a, atol=1e-5) and torch.allclose(fast_j, ref_j, atol=1e-5)


def test_bf16_planning_of_an_ensemble_returns_the_fp32_objective_of_its_choice():
    """Wide members take their Adam steps in bf16; the choice is rescored in fp32, so its value
    is the reference objective of that action, and it lies close to the fp32 planner's."""
    nets = ensemble(4, width=128, normalise=True)
    obs = torch.randn(2, 5)
    action, value = Planner(nets, starts=64, bf16=True, disagreement_cost=4.0).plan(
        obs, 5, 0.99, generator=torch.Generator().manual_seed(0))
    exact = objective(nets, obs[:, None], action[:, None], 0.99, None, 0.0, 4.0)[:, 0]
    assert torch.allclose(value, exact, atol=1e-5)
    _, fp32 = Planner(nets, starts=64, bf16=False, disagreement_cost=4.0).plan(
        obs, 5, 0.99, generator=torch.Generator().manual_seed(0))
    assert torch.allclose(value, fp32, atol=0.05 * fp32.abs().max().item())


def two_peaks_one_unknown() -> MVCNetworks:
    """f_R: tents of height 1 at a = -0.6 and 2 at a = 0.5 (as in test_planner); f_V = 0; one
    member predicts no change, the other 10 * relu(a - 0.3), so the two disagree only right of
    0.3: at the higher peak u = (10 * 0.2 / 2)^2 = 1."""
    nets = tent_networks(model_ensemble=2)
    with torch.no_grad():
        hidden, out = linear_layers(nets.transition_1.net)
        hidden.weight[0, 1], hidden.bias[0], out.weight[0, 0] = 1.0, -0.3, 10.0
    return nets


@pytest.mark.parametrize("k", [0, 10])
def test_a_disagreement_cost_above_a_peaks_worth_moves_the_choice_to_the_known_peak(k):
    nets = two_peaks_one_unknown()
    obs = torch.zeros(1, 1)
    u = nets.disagreement(obs, torch.tensor([[-0.6], [0.3], [0.5]]))
    assert torch.allclose(u, torch.tensor([0.0, 0.0, 1.0]))
    free, _ = Planner(nets, starts=200, bf16=False).plan(
        obs, k, 0.9, generator=torch.Generator().manual_seed(0))
    wary, value = Planner(nets, starts=200, bf16=False, disagreement_cost=3.0).plan(
        obs, k, 0.9, generator=torch.Generator().manual_seed(0))
    assert abs(free.item() - 0.5) < 0.03  # J(0.5) = 2 without the cost, 2 - 3 with it
    assert abs(wary.item() + 0.6) < 0.03 and 0.9 < value.item() <= 1.0


def test_a_disagreement_cost_needs_an_ensemble():
    with pytest.raises(ValueError, match=r"disagreement_cost > 0 needs model_ensemble >= 2"):
        MVCConfig(disagreement_cost=1.0).validate()
    with pytest.raises(ValueError, match=r"model_ensemble must lie in \(0, inf\), got 0"):
        MVCConfig(model_ensemble=0).validate()
    with pytest.raises(ValueError, match="needs an ensemble f_T"):
        Planner(ensemble(members=1), disagreement_cost=1.0)


TINY = MVCConfig(**TINY_MVC, model_train_every=5, normalise=True, model_ensemble=3,
                 disagreement_cost=0.5)


def test_every_member_trains_on_the_batch_and_the_loss_is_their_mean():
    env = gym.make("PendulumXi-v0")
    agent = MVCAgent(env.observation_space, env.action_space, TINY, seed=1)
    rng = np.random.default_rng(0)
    for _ in range(40):
        agent.replay.add(torch.as_tensor(rng.normal(size=3), dtype=torch.float32),
                         torch.zeros(1), 0.0, torch.zeros(3), False)
    batch = agent.replay.sample(16, torch.Generator().manual_seed(0))
    obs, action = batch["obs"], batch["action"]
    expected = np.mean([m.regression_loss(obs, action, batch["next_obs"] - obs).item()
                        for m in agent.nets.transition_members])
    before = [linear_layers(m.net)[0].weight.clone() for m in agent.nets.transition_members]
    losses = agent.update_model(batch)
    assert losses["transition"] == pytest.approx(expected, rel=1e-6)
    for old, m in zip(before, agent.nets.transition_members, strict=True):
        assert not torch.equal(old, linear_layers(m.net)[0].weight)


def test_an_ensemble_agent_learns_saves_and_loads_to_the_same_actions(tmp_path):
    model = MVC(gym.make("PendulumXi-v0", max_episode_steps=20), seed=2, config=TINY)
    model.learn(30)
    nets = model.agent.nets
    # Normalisation reaches every member alike.
    scales = [m.net[-1].scale for m in nets.transition_members]
    assert not torch.equal(scales[0], torch.ones(3))
    assert all(torch.equal(scales[0], s) for s in scales[1:])
    path = model.save(tmp_path / "run")
    loaded = MVC.load(path, env=gym.make("PendulumXi-v0"))
    assert loaded.agent.config.model_ensemble == 3 and loaded.agent.planner.disagreement_cost == 0.5
    for name, value in nets.state_dict().items():
        assert torch.equal(value, loaded.agent.nets.state_dict()[name]), name
    obs = np.random.default_rng(0).normal(size=(4, 3)).astype(np.float32)
    assert np.array_equal(model.predict(obs, deterministic=True)[0],
                          loaded.predict(obs, deterministic=True)[0])
    from dataclasses import replace

    loaded.agent.reconfigure(replace(TINY, disagreement_cost=2.0))
    assert loaded.agent.planner.disagreement_cost == 2.0
    with pytest.raises(ValueError, match=r"cannot change model_ensemble \(agent: 3, asked: 2\)"):
        loaded.agent.reconfigure(replace(TINY, model_ensemble=2))
    single = MVC(gym.make("PendulumXi-v0"), seed=2, config=replace(TINY, model_ensemble=1,
                                                                  disagreement_cost=0.0))
    with pytest.raises(ValueError, match="disagreement_cost > 0 needs model_ensemble >= 2"):
        single.agent.reconfigure(replace(single.agent.config, disagreement_cost=1.0))
