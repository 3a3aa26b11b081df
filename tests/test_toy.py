"""The illustrative MDP of Sec. 3: Table 1, the transition rule, and both fine-tunings."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from mvc_bench import toy

# Table 1 of the paper: (V*(s0), V*(s1), V*(s2)), (a*(s0), a*(s1), a*(s2)).
TABLE_1 = {
    "source": ((0.6, 0.3, 0.2), (-0.7, -0.7, 0.8)),
    "target": ((0.6, 0.2, 0.3), (0.7, -0.8, 0.7)),
}


@pytest.mark.parametrize("domain, mdp", [("source", toy.SOURCE), ("target", toy.TARGET)])
@pytest.mark.parametrize("clip_actions", [False, True])
def test_optimal_solution_reproduces_table_1(domain, mdp, clip_actions):
    mdp = toy.ToyMDP(mdp.f1, mdp.f2, clip_actions=clip_actions)
    values, actions = toy.optimal_solution(mdp)
    expected_values, expected_actions = TABLE_1[domain]
    np.testing.assert_allclose(values[:3], expected_values, atol=1e-3)
    np.testing.assert_allclose(actions, expected_actions, atol=1e-3)
    assert values[toy.GOAL] == values[toy.FAILURE] == 0.0


@pytest.mark.parametrize("f1, f2", [(0.3, 0.9), (0.9, 0.3), (0.5, 0.6), (1.0, 0.2)])
def test_optimal_policy_follows_the_papers_formula(f1, f2):
    # Sec. 3: a0* = -f1 if f1 < f2 else f2; a*(s1) = -f1; a*(s2) = f2.
    values, actions = toy.optimal_solution(toy.ToyMDP(f1, f2))
    assert actions.tolist() == pytest.approx([-f1 if f1 < f2 else f2, -f1, f2])
    assert values[:3].tolist() == pytest.approx([2 * (1 - min(f1, f2)), 1 - f1, 1 - f2])


def test_equal_parameters_tie_and_the_tie_goes_left():
    # With f1 = f2 both paths are optimal; the solver's documented tie rule picks the leftmost.
    values, actions = toy.optimal_solution(toy.ToyMDP(0.5, 0.5))
    assert values[toy.S0] == pytest.approx(1.0)
    assert actions.tolist() == pytest.approx([-0.5, -0.5, 0.5])


def test_transition_rule_and_rewards_in_the_target():
    mdp = toy.TARGET  # f1 = 0.8, f2 = 0.7
    actions = np.array([-1.5, -0.8, -0.79, 0.0, 0.69, 0.7, 1.2])
    for state, expected in (
        (toy.S0, [toy.S1, toy.S1, toy.FAILURE, toy.FAILURE, toy.FAILURE, toy.S2, toy.S2]),
        (toy.S1, [toy.GOAL, toy.GOAL] + [toy.FAILURE] * 5),
        (toy.S2, [toy.FAILURE] * 5 + [toy.GOAL, toy.GOAL]),
    ):
        next_state, reward = mdp.step(state, actions)
        assert next_state.tolist() == expected
        failed = next_state == toy.FAILURE
        np.testing.assert_allclose(reward[failed], -5.0)
        np.testing.assert_allclose(reward[~failed], 1 - np.abs(actions[~failed]))
    # Clipping changes the reward of out-of-range actions, never their next state.
    clipped = toy.ToyMDP(0.8, 0.7, clip_actions=True)
    next_state, reward = clipped.step(toy.S0, np.array([-1.5, 1.2]))
    assert next_state.tolist() == [toy.S1, toy.S2]
    assert reward.tolist() == [0.0, 0.0]


@pytest.mark.parametrize("bad", [0.0, -0.1, 1.5, float("nan"), "0.7"])
def test_invalid_parameters_are_rejected(bad):
    with pytest.raises(ValueError, match="f1 must be a number in"):
        toy.ToyMDP(bad, 0.7)


@pytest.mark.parametrize("clip_actions", [False, True])
def test_expected_return_matches_sampled_episodes(clip_actions):
    mdp = toy.ToyMDP(0.8, 0.7, clip_actions=clip_actions)
    mu, sigma = np.array([-0.7, -0.7, 0.8]), np.array([1.0, 0.6, 0.3])
    exact = toy.expected_return(mdp, mu, sigma)[toy.S0]
    noise = np.random.default_rng(0).standard_normal((20, 20_000, 2))
    _, _, returns = toy.policy_gradient(mdp, np.tile(mu, (20, 1)), np.tile(sigma, (20, 1)), noise)
    standard_error = returns.std() / np.sqrt(len(returns))
    assert abs(returns.mean() - exact) < 4 * standard_error + 1e-3
    # A near-deterministic policy just inside the thresholds earns V*.
    inside = np.array([0.7 + 1e-3, -0.8 - 1e-3, 0.7 + 1e-3])
    assert toy.expected_return(toy.TARGET, inside, np.full(3, 1e-4))[toy.S0] == pytest.approx(
        0.6, abs=3e-3
    )


def test_reinforce_estimate_is_the_gradient_of_the_exact_return():
    mdp = toy.TARGET
    mu, sigma = np.array([-0.6, -0.9, 0.9]), np.array([0.8, 0.5, 0.4])
    runs = 20
    noise = np.random.default_rng(1).standard_normal((runs, 20_000, 2))
    grad_mu, grad_sigma, _ = toy.policy_gradient(
        mdp, np.tile(mu, (runs, 1)), np.tile(sigma, (runs, 1)), noise
    )

    def exact_return(mu_: np.ndarray, sigma_: np.ndarray) -> float:
        return toy.expected_return(mdp, mu_, sigma_)[toy.S0]

    h = 1e-5
    for params, estimate in ((mu, grad_mu), (sigma, grad_sigma)):
        for state in toy.DECISION_STATES:
            up, down = params.copy(), params.copy()
            up[state] += h
            down[state] -= h
            if params is mu:
                finite_difference = (exact_return(up, sigma) - exact_return(down, sigma)) / (2 * h)
            else:
                finite_difference = (exact_return(mu, up) - exact_return(mu, down)) / (2 * h)
            column = estimate[:, state]
            standard_error = column.std() / np.sqrt(runs)
            assert abs(column.mean() - finite_difference) < 4 * standard_error + 1e-3, (state, params is mu)


def test_value_iteration_switches_path_and_converges_to_the_target_optimum():
    source_values, _ = toy.optimal_solution(toy.SOURCE)
    target_values, _ = toy.optimal_solution(toy.TARGET)
    run = toy.value_iteration(toy.TARGET, source_values, iterations=10_000, step_size=1e-3)
    greedy_s0 = run.greedy[:, toy.S0]
    # At iteration 0 both paths are worth 0.5 (0.2 + 0.3 = 0.3 + 0.2); the tie goes to the old path.
    assert run.iterations[:3] == [0, 1, 2]
    assert greedy_s0[0] == pytest.approx(-0.8)
    np.testing.assert_allclose(greedy_s0[1:], 0.7)
    # One sweep of Eq. 1 by hand: V(s1) <- 0.999 * 0.3 + 0.001 * (1 - 0.8).
    assert run.values[1].tolist() == pytest.approx([0.999 * 0.6 + 0.001 * 0.5, 0.2999, 0.2001])
    np.testing.assert_allclose(run.values[-1], target_values[:3], atol=1e-3)
    errors = np.abs(run.values - target_values[:3]).max(axis=1)
    assert np.all(np.diff(errors[1:]) <= 1e-12)  # a contraction once the s0 backup has caught up


def test_reinforce_stays_on_the_old_path_and_each_seed_is_independent():
    _, source_actions = toy.optimal_solution(toy.SOURCE)
    run = toy.reinforce(toy.TARGET, source_actions, [0, 1, 2], iterations=3_000, record_every=1_000)
    assert run.iterations[-4:] == [50, 1000, 2000, 3000]
    assert run.mu.shape == run.sigma.shape == (3, len(run.iterations), 3)
    np.testing.assert_allclose(run.mu[:, 0], np.tile(source_actions, (3, 1)))
    np.testing.assert_allclose(run.sigma[:, 0], 1.0)
    mu_s0 = run.mu[:, :, toy.S0]
    assert np.all(mu_s0[:, -1] < -0.72)  # pushed further left, away from the failure interval
    assert np.all(mu_s0 < 0.0)
    # Seed 2 alone, stopped early, retraces seed 2 of the batch exactly.
    alone = toy.reinforce(toy.TARGET, source_actions, [2], iterations=1_000, record_every=1_000)
    assert alone.iterations == run.iterations[:-2]
    np.testing.assert_array_equal(alone.mu[0], run.mu[2, :-2])
    np.testing.assert_array_equal(alone.sigma[0], run.sigma[2, :-2])


def test_transfer_traces_round_trip_through_json_and_png(tmp_path):
    traces = toy.transfer_traces(seeds=2, pg_iterations=500, vi_iterations=200, record_every=100)
    png, data = toy.write_results(traces, tmp_path)
    assert png == tmp_path / "toy_transfer.png" and data == tmp_path / "data" / "toy_transfer.json"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    loaded = json.loads(data.read_text())
    assert loaded == json.loads(json.dumps(traces.to_dict()))
    assert loaded["source_optimum"]["a"] == {"s0": -0.7, "s1": -0.7, "s2": 0.8}
    assert loaded["target_optimum"]["V"] == {"s0": 0.6, "s1": 0.2, "s2": 0.3}
    assert loaded["pg"]["seeds"] == [0, 1] and loaded["pg"]["escape_count"] == 0
    assert loaded["pg"]["mu_s0"][0][0] == -0.7
    assert loaded["vi"]["switch_iteration"] == 1
    assert loaded["config"]["pg_iterations"] == 500


def test_cli_toy_writes_results(tmp_path):
    from mvc_cli import app

    result = CliRunner().invoke(
        app,
        ["toy", "--seeds", "2", "--pg-iterations", "300", "--vi-iterations", "100", "--out", str(tmp_path)],
    )
    assert result.exit_code == 0, result.output
    assert "escaped to the new path (mu(s0) > 0): 0/2" in result.output
    assert "from iteration 1" in result.output
    assert json.loads((tmp_path / "data" / "toy_transfer.json").read_text())["config"]["seeds"] == 2


@pytest.mark.parametrize(
    "args, message",
    [
        (["--seeds", "0"], "--seeds must be at least 1"),
        (["--episodes", "-3"], "--episodes must be at least 1"),
    ],
)
def test_cli_toy_rejects_bad_input_with_one_line(args, message):
    from mvc_cli import app

    result = CliRunner().invoke(app, ["toy", *args])
    assert result.exit_code == 2
    assert message in result.output
    assert "Traceback" not in result.output
