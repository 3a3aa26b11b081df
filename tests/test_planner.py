"""The planner: multi-start Adam finds known maximisers, stays in bounds, is batched, and the
fast path gives the eager autograd planner's result."""

import pytest
import torch
from tent_nets import tent_networks

from mvc_agent.config import MVCConfig
from mvc_agent.networks import MVCNetworks, linear_layers
from mvc_agent.planner import Gate, Planner, adam_ascent, objective, plan_reference

torch.set_num_threads(1)


def quadratic(center):
    center = torch.tensor(center)

    def value_and_grad(a):
        return -((a - center) ** 2).sum(-1), -2.0 * (a - center)

    return value_and_grad


def test_adam_ascent_finds_the_maximiser_of_a_concave_quadratic():
    starts = torch.rand((16, 2), generator=torch.Generator().manual_seed(0)) * 2 - 1
    found = adam_ascent(quadratic([0.3, -0.5]), starts, k=300, lr=0.1)
    assert torch.allclose(found, torch.tensor([0.3, -0.5]).expand(16, 2), atol=0.02)


def test_adam_ascent_keeps_actions_inside_the_bounds():
    seen = []
    fn = quadratic([1.7, -3.0])

    def spy(a):
        seen.append(a.clone())
        return fn(a)

    starts = torch.rand((8, 2), generator=torch.Generator().manual_seed(1)) * 2 - 1
    found = adam_ascent(spy, starts, k=50, lr=0.1)
    assert torch.equal(found, torch.tensor([1.0, -1.0]).expand(8, 2))
    assert all(a.abs().max() <= 1.0 for a in seen)
    assert len(seen) == 50  # one evaluation of all starts per Adam step


def test_adam_ascent_matches_torch_optim_adam():
    starts = torch.rand((5, 3), generator=torch.Generator().manual_seed(2)) * 2 - 1
    fn = quadratic([0.2, 0.1, -0.4])
    ours = adam_ascent(fn, starts, k=7, lr=0.1)
    a = starts.clone().requires_grad_(True)
    opt = torch.optim.Adam([a], lr=0.1, maximize=True)
    for _ in range(7):
        opt.zero_grad()
        fn(a)[0].sum().backward()
        opt.step()
        with torch.no_grad():
            a.clamp_(-1, 1)
    assert torch.allclose(ours, a.detach(), atol=1e-6)


def test_objective_of_the_tent_networks_is_the_known_two_peak_function():
    nets = tent_networks()
    a = torch.tensor([[-0.6], [0.5], [0.0], [-0.5], [0.55]])
    j = objective(nets, torch.zeros(1, 1), a, gamma=0.9, gate=None)
    assert torch.allclose(j, torch.tensor([1.0, 2.0, 0.0, 0.5, 1.0]), atol=1e-6)


@pytest.mark.parametrize("bf16", [False, True])
def test_multi_start_finds_the_global_peak_where_one_start_does_not(bf16):
    nets = tent_networks()
    obs = torch.zeros(1, 1)
    planner = Planner(nets, starts=200, lr=0.1, bf16=bf16)
    action, value = planner.plan(obs, k=10, gamma=0.9, generator=torch.Generator().manual_seed(0))
    assert abs(action.item() - 0.5) < 0.02 and value.item() > 1.8
    # A single start in the first tent's basin climbs to the lower peak.
    single = adam_ascent(
        lambda a: (objective(nets, obs, a, 0.9, None), _autograd_grad(nets, obs, a)),
        torch.tensor([[-0.75]]), k=30, lr=0.05,
    )
    assert abs(single.item() + 0.6) < 0.1


def test_action_cost_is_subtracted_from_the_objective_as_c_times_the_mean_square_action():
    nets = tent_networks()
    a = torch.tensor([[-0.6], [0.5], [0.0], [-0.5]])
    j = objective(nets, torch.zeros(1, 1), a, gamma=0.9, gate=None, action_cost=3.0)
    assert torch.allclose(j, torch.tensor([1.0 - 1.08, 2.0 - 0.75, 0.0, 0.5 - 0.75]), atol=1e-6)


@pytest.mark.parametrize("k", [0, 10])
def test_an_action_cost_above_a_peaks_worth_moves_the_choice_to_the_gentlest_action(k):
    """J = tents - 9 a^2: the higher tent (2 at a = 0.5) now scores 2 - 2.25 < 0 = J(0)."""
    nets = tent_networks()
    obs = torch.zeros(1, 1)
    free, _ = Planner(nets, starts=200, bf16=False).plan(
        obs, k, 0.9, generator=torch.Generator().manual_seed(0))
    costly, value = Planner(nets, starts=200, bf16=False, action_cost=9.0).plan(
        obs, k, 0.9, generator=torch.Generator().manual_seed(0))
    assert abs(free.item() - 0.5) < 0.03
    assert abs(costly.item()) < 0.03 and -0.01 < value.item() <= 0.0
    ref, ref_value = plan_reference(nets, obs, k, 0.9, starts=200, action_cost=9.0,
                                    generator=torch.Generator().manual_seed(0))
    assert torch.allclose(costly, ref, atol=1e-5) and torch.allclose(value, ref_value, atol=1e-6)


def _autograd_grad(nets, obs, a):
    a = a.clone().requires_grad_(True)
    objective(nets, obs, a, 0.9, None).sum().backward()
    return a.grad


def normalised(nets: MVCNetworks, seed: int = 0) -> MVCNetworks:
    """`nets` (built with normalise on) with non-trivial standardisation of inputs and outputs."""
    g = torch.Generator().manual_seed(seed)
    d = nets.obs_dim

    def moments(n):
        return torch.randn(n, generator=g), torch.rand(n, generator=g) * 2 + 0.1

    nets.set_normalisation(moments(d), moments(d), moments(1))
    return nets


def random_networks(seed=0, width=32, reward_hidden=None, normalise=False) -> MVCNetworks:
    torch.manual_seed(seed)
    config = MVCConfig(transition_hidden=[width, width], reward_hidden=reward_hidden or [width, width],
                       termination_hidden=[width, width], value_hidden=[width, width // 2],
                       normalise=normalise)
    nets = MVCNetworks(5, 3, config)
    return normalised(nets, seed) if normalise else nets


@pytest.mark.parametrize("action_cost", [0.0, 0.7], ids=["no cost", "action cost"])
@pytest.mark.parametrize("normalise", [False, True], ids=["raw", "normalised"])
@pytest.mark.parametrize("reward_hidden", [None, [16]], ids=["one stack", "two stacks"])
@pytest.mark.parametrize("gate", [None, Gate(0.5, 0.2)])
def test_hand_written_gradient_equals_autograd(gate, reward_hidden, normalise, action_cost):
    """The (s, a) networks are stacked by layer sizes: all in one, or the reward net apart."""
    nets = random_networks(reward_hidden=reward_hidden, normalise=normalise)
    obs = torch.randn(1, 5)
    a = torch.rand(40, 3) * 2 - 1
    planner = Planner(nets, bf16=False, action_cost=action_cost)
    stacks, value_layers = planner._weights(False, gate is not None)
    firsts = [stack.first(obs) for stack in stacks]
    value, grad = planner._evaluate(stacks, value_layers, firsts, obs, a, 0.9, gate, True)
    a_ref = a.clone().requires_grad_(True)
    j = objective(nets, obs, a_ref, 0.9, gate, action_cost)
    j.sum().backward()
    assert torch.allclose(value, j.detach(), atol=1e-5)
    assert torch.allclose(grad, a_ref.grad, atol=1e-5)


@pytest.mark.parametrize("normalise", [False, True], ids=["raw", "normalised"])
@pytest.mark.parametrize("gate", [None, Gate()])
def test_fast_planner_chooses_the_reference_planners_actions_for_a_batch(gate, normalise):
    """With normalisation the planner reads the networks with their `Affine` maps folded in."""
    nets = random_networks(1, normalise=normalise)
    obs = torch.randn(3, 5)
    ref_a, ref_j = plan_reference(nets, obs, 10, 0.99, gate, starts=64,
                                  generator=torch.Generator().manual_seed(3))
    fast_a, fast_j = Planner(nets, starts=64, bf16=False).plan(
        obs, 10, 0.99, gate, generator=torch.Generator().manual_seed(3))
    assert fast_a.shape == (3, 3) and fast_j.shape == (3,)
    assert torch.allclose(fast_a, ref_a, atol=1e-5)
    assert torch.allclose(fast_j, ref_j, atol=1e-5)


def test_bf16_gradient_on_wide_networks_is_close_to_fp32():
    nets = random_networks(3, width=128)
    obs = torch.randn(1, 5)
    a = torch.rand(200, 3) * 2 - 1
    planner = Planner(nets, bf16=True)
    results = []
    for bf16 in (False, True):
        stacks, value_layers = planner._weights(bf16, False)
        assert {w.dtype for stack in stacks for w, _, _ in stack.layers} == {
            torch.bfloat16 if bf16 else torch.float32}
        firsts = [stack.first(obs).to(stack.layers[0][0].dtype) for stack in stacks]
        results.append(planner._evaluate(stacks, value_layers, firsts, obs, a, 0.99, None, True))
    (j32, g32), (j16, g16) = results
    assert j16.dtype == g16.dtype == torch.float32
    assert (j16 - j32).abs().max() <= 0.02 * j32.abs().max()
    assert torch.nn.functional.cosine_similarity(g16, g32, dim=1).min() > 0.99


def test_bf16_planner_returns_the_fp32_objective_of_each_chosen_action():
    nets = random_networks(4, width=128)
    obs = torch.randn(3, 5)
    action, value = Planner(nets, starts=50, bf16=True).plan(
        obs, 5, 0.99, Gate(), generator=torch.Generator().manual_seed(5))
    assert action.shape == (3, 3) and value.shape == (3,)
    expected = objective(nets, obs[:, None, :], action[:, None, :], 0.99, Gate())[:, 0]
    assert torch.allclose(value, expected, atol=1e-5)
    # The bf16 steps climb as the fp32 ones do: above the best random start (k = 0), and within
    # 2 % of the fp32 planner's objective from the same starts.
    _, start_value = Planner(nets, starts=50, bf16=True).plan(
        obs, 0, 0.99, Gate(), generator=torch.Generator().manual_seed(5))
    _, fp32_value = Planner(nets, starts=50, bf16=False).plan(
        obs, 5, 0.99, Gate(), generator=torch.Generator().manual_seed(5))
    assert torch.all(value > start_value)
    assert torch.all(value >= fp32_value - 0.02 * fp32_value.abs())


def test_networks_narrower_than_the_bf16_width_plan_exactly_in_fp32_with_bf16_on():
    nets = random_networks(2)
    obs = torch.randn(4, 5)
    a32, j32 = Planner(nets, starts=200, bf16=False).plan(
        obs, 10, 0.99, generator=torch.Generator().manual_seed(4))
    a16, j16 = Planner(nets, starts=200, bf16=True).plan(
        obs, 10, 0.99, generator=torch.Generator().manual_seed(4))
    assert torch.equal(a16, a32) and torch.equal(j16, j32)


def test_reference_planner_runs_each_network_once_per_adam_step_for_all_starts():
    nets = random_networks()
    calls = []
    nets.reward.register_forward_hook(lambda m, args, out: calls.append(out.shape))
    plan_reference(nets, torch.randn(1, 5), k=4, gamma=0.9, starts=200)
    assert calls == [torch.Size([1, 200, 1])] * 5  # 4 Adam steps + the final scoring


def test_planner_reads_updated_weights():
    nets = random_networks()
    planner = Planner(nets, bf16=False)
    obs = torch.randn(1, 5)
    before = planner.plan(obs, 0, 0.9, generator=torch.Generator().manual_seed(0))[1]
    with torch.no_grad():
        linear_layers(nets.reward.net)[-1].bias.add_(1.0)
    after = planner.plan(obs, 0, 0.9, generator=torch.Generator().manual_seed(0))[1]
    assert torch.allclose(after, before + 1.0, atol=1e-5)


def test_a_sequence_of_two_tent_actions_scores_the_first_tent_plus_the_discounted_second():
    """f_T = 0 and f_V = 0: J_2(s, [a0, a1]) = tent(a0) + gamma * tent(a1)."""
    nets = tent_networks()
    a = torch.tensor([[-0.6, 0.5], [0.5, 0.5], [0.0, -0.6], [0.55, 0.0]])
    j = objective(nets, torch.zeros(1, 1), a, gamma=0.9, gate=None)
    assert torch.allclose(j, torch.tensor([1.0 + 1.8, 2.0 + 1.8, 0.9, 1.0]), atol=1e-6)
    cost = objective(nets, torch.zeros(1, 1), a, gamma=0.9, gate=None, action_cost=2.0)
    expected = j - 2.0 * (a[:, 0] ** 2 + 0.9 * a[:, 1] ** 2)
    assert torch.allclose(cost, expected, atol=1e-6)


def test_the_gated_lookahead_is_the_nested_sum_through_the_model():
    """J_2 = r0 + g0 gamma (r1 + g1 gamma V(s2)), from the networks' own outputs step by step."""
    nets = random_networks(5)
    gate, gamma = Gate(0.5, 0.3), 0.9
    obs = torch.randn(4, 5)
    a0, a1 = torch.rand(4, 3) * 2 - 1, torch.rand(4, 3) * 2 - 1

    def g(s, a):
        return torch.sigmoid((gate.threshold - torch.sigmoid(nets.termination(s, a)[:, 0]))
                             / gate.temperature)

    with torch.no_grad():
        s1 = obs + nets.transition(obs, a0)
        s2 = s1 + nets.transition(s1, a1)
        nested = nets.reward(obs, a0)[:, 0] + g(obs, a0) * gamma * (
            nets.reward(s1, a1)[:, 0] + g(s1, a1) * gamma * nets.value(s2)[:, 0])
        j = objective(nets, obs, torch.cat([a0, a1], -1), gamma, gate)
    assert torch.allclose(j, nested, atol=1e-5)


def myopic_networks() -> MVCNetworks:
    """s' = s + a, f_R(s, a) = a - 4 relu(s), f_V = 0. From s = 0 one step pays most for a = 1,
    but it leads where every step costs 4 s: two steps ahead, a0 = 0 then a1 = 1 is best."""
    config = MVCConfig(transition_hidden=[1], reward_hidden=[2], termination_hidden=[1],
                       value_hidden=[1])
    nets = MVCNetworks(1, 1, config)
    with torch.no_grad():
        for p in nets.parameters():
            p.zero_()
        first, out = linear_layers(nets.transition.net)  # relu(a + 1) - 1 = a on [-1, 1]
        first.weight[0, 1], first.bias[0], out.weight[0, 0], out.bias[0] = 1.0, 1.0, 1.0, -1.0
        first, out = linear_layers(nets.reward.net)  # units relu(a + 1), relu(s)
        first.weight[0, 1], first.bias[0], first.weight[1, 0] = 1.0, 1.0, 1.0
        out.weight[0] = torch.tensor([1.0, -4.0])
        out.bias[0] = -1.0
    return nets


@pytest.mark.parametrize("k", [0, 10])
def test_a_two_step_horizon_sees_past_the_myopic_choice_and_matches_the_reference(k):
    nets = myopic_networks()
    obs = torch.zeros(1, 1)
    seed = torch.Generator().manual_seed
    one, _ = Planner(nets, starts=200, bf16=False).plan(obs, k, 0.9, generator=seed(0))
    two, j2 = Planner(nets, starts=200, bf16=False, horizon=2).plan(obs, k, 0.9, generator=seed(0))
    assert one.item() > 0.97
    assert two.shape == (1, 1) and abs(two.item()) < 0.1 and 0.8 < j2.item() <= 0.9 + 1e-6
    ref, ref_j = plan_reference(nets, obs, k, 0.9, starts=200, generator=seed(0), horizon=2)
    assert torch.allclose(two, ref, atol=1e-5) and torch.allclose(j2, ref_j, atol=1e-5)


def test_a_horizon_below_one_is_refused():
    with pytest.raises(ValueError, match="horizon must be a whole number >= 1, got 0"):
        Planner(tent_networks(), horizon=0)
    with pytest.raises(ValueError, match="planner_horizon must lie in"):
        MVCConfig(planner_horizon=0).validate()
