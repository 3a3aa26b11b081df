"""The agent: action mapping, k schedule, transfer preparation, noise, replay, and the SB3 duck type."""

import time

import gymnasium as gym
import numpy as np
import pytest
import torch
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from tiny_agents import TINY_MVC

import mvc_envs  # noqa: F401 - registers the Xi ids
from mvc_agent import MVC, MVCConfig
from mvc_agent.networks import linear_layers
from mvc_agent.noise import OrnsteinUhlenbeckNoise
from mvc_agent.planner import Gate
from mvc_agent.replay import ReplayBuffer

torch.set_num_threads(1)

TINY = TINY_MVC


def short_env(env_id="PendulumXi-v0", steps=20, **kwargs):
    return gym.make(env_id, max_episode_steps=steps, **kwargs)


def test_actions_map_affinely_onto_the_env_bounds_and_back():
    model = MVC(short_env(), config=MVCConfig(**TINY))
    agent = model.agent
    env_action = agent.to_env_action(torch.tensor([[-1.0], [0.0], [0.5], [1.0]]))
    assert np.allclose(env_action[:, 0], [-2.0, 0.0, 1.0, 2.0])
    assert env_action.dtype == np.float32
    assert torch.allclose(agent.to_normalised(np.array([1.0])), torch.tensor([0.5]))
    assert torch.equal(agent.to_normalised(np.array([7.0])), torch.tensor([1.0]))


def test_k_grows_on_schedule_and_is_fixed_after_prepare_transfer():
    config = MVCConfig(**TINY, k_initial=1, k_increase_every=10, k_max=3, transfer_k=7)
    model = MVC(short_env(), seed=0, config=config)
    seen = []
    model.learn(45, callback=lambda info: seen.append(model.agent.k))
    assert seen[8:12] == [1, 2, 2, 2] and seen[-1] == 3  # k after step 10 is 2; capped at 3
    assert len(model.agent.replay) == 45 and model.num_timesteps == 45
    model.agent.noise.sample()
    model.prepare_transfer()
    agent = model.agent
    assert (agent.k, len(agent.replay), agent.steps, agent.noise.steps) == (7, 0, 0, 0)
    assert torch.count_nonzero(agent.noise.x) == 0
    assert agent.total_steps == 45 and agent.phase == "transfer"
    assert model.run.source_env_id == "PendulumXi-v0"


def test_termination_gate_turns_on_once_a_termination_is_seen():
    env = gym.make("InvertedPendulumXi-v0")
    config = MVCConfig(**TINY, random_steps=50, termination_threshold=0.3, termination_temperature=0.2)
    model = MVC(env, seed=0, config=config)
    assert model.agent.gate is None
    model.learn(50)  # random actions topple the pole within a few dozen steps
    episodes = [r for r in model.metrics if r["kind"] == "episode"]
    assert episodes and all(r["length"] < 50 for r in episodes)
    # Every episode that ended within the 50 steps ended by a fall, and each was counted.
    assert model.agent.terminations_seen == len(episodes)
    assert model.agent.gate == Gate(0.3, 0.2)


def _gates_while_learning(model, env, steps):
    """The gate of every planner call (evaluations included) during `model.learn(steps)`."""
    gates, plan = [], model.agent.planner.plan

    def spy(obs, k, gamma, gate=None, generator=None):
        gates.append(gate)
        return plan(obs, k, gamma, gate, generator)

    model.agent.planner.plan = spy
    model.learn(steps, eval_env=env, eval_every=steps, eval_episodes=1)
    return gates


@pytest.mark.parametrize("env_id, terminates", [("InvertedPendulumXi-v0", True),
                                                ("PendulumXi-v0", False)])
def test_a_transferred_agent_keeps_the_gate_its_source_was_trained_with(tmp_path, env_id, terminates):
    model = MVC(short_env(env_id, steps=30), seed=0, config=MVCConfig(**TINY, random_steps=60))
    model.learn(60)
    assert (model.agent.terminations_seen > 0) is terminates
    model.save(tmp_path / "source")
    target = short_env(env_id, steps=30, gravity=-15.0)
    model = MVC.load(tmp_path / "source", env=target)
    model.prepare_transfer()
    assert len(model.agent.replay) == 0
    gates = _gates_while_learning(model, short_env(env_id, steps=30, gravity=-15.0), 10)
    # From the zero-shot evaluation on: every call gated after a terminating source, none after
    # one that only truncated.
    assert len(gates) >= 10 + 2
    assert all((g is not None) is terminates for g in gates)


def test_ou_noise_decays_linearly_and_resets():
    noise = OrnsteinUhlenbeckNoise(2, sigma=0.15, theta=0.3, dt=0.04, decay_steps=10, final_scale=0.1)
    g, replay = torch.Generator().manual_seed(0), torch.Generator().manual_seed(0)
    # x <- x - theta x dt + sigma sqrt(dt) N(0, 1), returned times the scale before the step.
    n1, n2 = torch.randn(2, generator=replay), torch.randn(2, generator=replay)
    x1 = 0.15 * 0.2 * n1
    x2 = x1 * (1 - 0.3 * 0.04) + 0.15 * 0.2 * n2
    torch.testing.assert_close(noise.sample(g), x1, rtol=1e-6, atol=0)
    torch.testing.assert_close(noise.sample(g), 0.91 * x2, rtol=1e-6, atol=0)
    noise.reset()
    scales = []
    for _ in range(12):
        scales.append(noise.scale)
        noise.sample(g)
    assert scales[0] == 1.0 and scales[5] == pytest.approx(0.55) and scales[11] == pytest.approx(0.1)
    noise.reset_episode()
    assert noise.steps == 12 and torch.count_nonzero(noise.x) == 0
    noise.reset()
    assert noise.steps == 0 and noise.scale == 1.0


def test_replay_buffer_is_a_ring():
    buffer = ReplayBuffer(1, 1, capacity=3)
    for i in range(5):
        buffer.add(torch.tensor([float(i)]), torch.zeros(1), float(i), torch.zeros(1), i == 4)
    assert len(buffer) == 3 and sorted(buffer.obs[:, 0].tolist()) == [2.0, 3.0, 4.0]
    state = buffer.state_dict()
    other = ReplayBuffer(1, 1, capacity=3)
    other.load_state_dict(state)
    assert torch.equal(other.reward, buffer.reward) and other.position == buffer.position == 2


def n_step_rows(buffer, n, gamma, stride=1):
    """Every stored row's n-step transition, keyed by its obs (row i is drawn from a batch big
    enough to hold every row)."""
    batch = buffer.sample_n_step(200, n, gamma, stride, torch.Generator().manual_seed(0))
    rows = {}
    for i in range(200):
        rows[tuple(batch["obs"][i].tolist())] = (
            batch["reward"][i].item(), tuple(batch["next_obs"][i].tolist()),
            batch["terminated"][i].item(), batch["discount"][i].item())
        assert batch["last_discount"][i].item() == batch["discount"][i].item() / gamma
    return rows


def fill(buffer, rows):
    for obs, reward, next_obs, terminated in rows:
        buffer.add(torch.tensor(obs, dtype=torch.float32), torch.zeros(1), reward,
                   torch.tensor(next_obs, dtype=torch.float32), terminated)


def test_n_step_transitions_sum_rewards_within_an_episode_and_stop_where_it_ends():
    buffer = ReplayBuffer(1, 1, capacity=10)
    # An episode that terminates (0 -> 3), one cut by a time limit (3 -> 12: it starts where the
    # first ended, and the next row starts from a reset state) and the newest rows (20 -> 0),
    # with unused zero rows after them.
    fill(buffer, [([0.0], 1.0, [1.0], False), ([1.0], 2.0, [2.0], False), ([2.0], 3.0, [3.0], True),
                  ([3.0], 4.0, [11.0], False), ([11.0], 5.0, [12.0], False),
                  ([20.0], 6.0, [21.0], False), ([21.0], 7.0, [0.0], False)])
    assert n_step_rows(buffer, 3, 0.5) == {
        (0.0,): (1 + 0.5 * 2 + 0.25 * 3, (3.0,), 1.0, 0.125),
        (1.0,): (2 + 0.5 * 3, (3.0,), 1.0, 0.25),
        (2.0,): (3.0, (3.0,), 1.0, 0.5),
        (3.0,): (4 + 0.5 * 5, (12.0,), 0.0, 0.25),
        (11.0,): (5.0, (12.0,), 0.0, 0.5),
        (20.0,): (6 + 0.5 * 7, (0.0,), 0.0, 0.25),
        # The newest row: the zero row after it is unused, though it starts at its next_obs.
        (21.0,): (7.0, (0.0,), 0.0, 0.5),
    }
    one = n_step_rows(buffer, 1, 0.5)
    assert one[(0.0,)] == (1.0, (1.0,), 0.0, 0.5) and one[(2.0,)] == (3.0, (3.0,), 1.0, 0.5)


def test_n_step_transitions_follow_each_env_in_a_round_and_stop_at_the_newest_row_of_a_ring():
    # Two envs side by side (stride 2), a ring of 4 rows that has overwritten its two oldest.
    buffer = ReplayBuffer(1, 1, capacity=4)
    fill(buffer, [([0.0], 1.0, [1.0], False), ([50.0], 10.0, [51.0], False),
                  ([1.0], 2.0, [2.0], False), ([51.0], 20.0, [52.0], False),
                  ([2.0], 3.0, [1.0], False), ([52.0], 30.0, [51.0], False)])
    # Rows 2.0 and 52.0 are the newest: the rows a round after them are the oldest, which start
    # at their next_obs (1.0, 51.0) and yet are not their continuation.
    assert n_step_rows(buffer, 2, 0.5, stride=2) == {
        (1.0,): (2 + 0.5 * 3, (1.0,), 0.0, 0.25),
        (51.0,): (20 + 0.5 * 30, (51.0,), 0.0, 0.25),
        (2.0,): (3.0, (1.0,), 0.0, 0.5),
        (52.0,): (30.0, (51.0,), 0.0, 0.5),
    }


def test_the_loop_stores_each_envs_rows_n_envs_apart_for_n_step_targets():
    model = MVC(short_env(), seed=0, config=MVCConfig(**TINY, n_envs=2, value_n_step=3))
    model.learn(40)  # two envs, episodes of 20 steps
    gamma, replay = model.config.gamma, model.agent.replay

    def whole_windows(stride):
        batch = replay.sample_n_step(400, 3, gamma, stride, torch.Generator().manual_seed(1))
        return torch.isclose(batch["discount"], torch.tensor(gamma**3)).float().mean().item()

    # Every window but those at an episode's last 2 steps is whole (18 of 20 rows); with a
    # stride of 1 none is, as the next row is the other env's.
    assert whole_windows(2) > 0.8 and whole_windows(1) == 0.0


def constant_value(agent, value: float) -> None:
    """Set f_V and f_V' to ``value`` everywhere."""
    with torch.no_grad():
        for net in (agent.nets.value, agent.nets.value_target):
            for p in net.parameters():
                p.zero_()
            linear_layers(net)[-1].bias.fill_(value)


def test_an_n_step_batch_bootstraps_with_gamma_to_the_steps_it_summed():
    agent = MVC(short_env(), seed=0, config=MVCConfig(**TINY, value_n_step=3, tau=1.0)).agent
    constant_value(agent, 4.0)
    obs = torch.zeros(2, 3)
    # V = 4 everywhere: targets 1.75 + 0.125 * 4 and 3 (terminated), errors -1.75 and -1.
    batch = {"obs": obs, "next_obs": obs, "reward": torch.tensor([1.75, 3.0]),
             "terminated": torch.tensor([0.0, 1.0]), "discount": torch.tensor([0.125, 0.5])}
    assert agent.update_value(batch) == pytest.approx((1.75**2 + 1.0) / 2)


@pytest.mark.parametrize("n_step", [1, 3])
def test_a_termination_cost_lowers_the_targets_of_terminating_transitions_only(n_step):
    config = MVCConfig(**TINY, value_n_step=n_step, tau=1.0, gamma=0.5, termination_cost=2.0)
    agent = MVC(short_env(), seed=0, config=config).agent
    constant_value(agent, 4.0)
    obs = torch.zeros(3, 3)
    batch = {"obs": obs, "next_obs": obs, "reward": torch.tensor([1.75, 3.0, 3.0]),
             "terminated": torch.tensor([0.0, 1.0, 1.0])}
    if n_step == 1:
        # V = 4 everywhere: targets 1.75 + 0.5 * 4, 3 - 2 and 3 - 2; errors -0.25, -3, -3.
        errors = [0.25, 3.0, 3.0]
    else:
        # The third row terminated at the third step it summed: its cost is discounted by 0.25.
        batch.update(discount=torch.tensor([0.125, 0.5, 0.125]),
                     last_discount=torch.tensor([0.25, 1.0, 0.25]))
        errors = [1.75, 3.0, 1.5]
    assert agent.update_value(batch) == pytest.approx(np.mean(np.square(errors)))


def test_predict_takes_single_and_batched_observations_and_sb3_evaluate_policy_runs():
    model = MVC(short_env(), seed=0, config=MVCConfig(**TINY))
    model.learn(40)
    single, state = model.predict(np.zeros(3, dtype=np.float32))
    assert single.shape == (1,) and state is None
    batch, _ = model.predict(np.zeros((4, 3), dtype=np.float32))
    assert batch.shape == (4, 1) and np.all(np.abs(batch) <= 2.0)
    # SB3's evaluate_policy runs MVC as it runs its own models: the returns are those of
    # stepping the same seeded envs by hand with batched predict.
    state = model._predict_generator.get_state()
    venv = make_vec_env("PendulumXi-v0", n_envs=2, env_kwargs={"max_episode_steps": 20}, seed=5)
    returns, lengths = evaluate_policy(model, venv, n_eval_episodes=2, return_episode_rewards=True)
    model._predict_generator.set_state(state)
    by_hand = make_vec_env("PendulumXi-v0", n_envs=2, env_kwargs={"max_episode_steps": 20}, seed=5)
    obs, totals = by_hand.reset(), np.zeros(2)
    for _ in range(20):
        obs, rewards, _, _ = by_hand.step(model.predict(obs, deterministic=True)[0])
        totals += rewards
    assert lengths == [20, 20]
    np.testing.assert_allclose(returns, totals, rtol=1e-6)
    assert len(set(np.round(returns, 3))) == 2  # two different episodes, both pinned


def test_learn_records_episodes_and_evaluations_including_step_zero():
    model = MVC(short_env(), seed=0, config=MVCConfig(**TINY))
    model.learn(50, eval_env=short_env(), eval_every=20, eval_episodes=1)
    evals = [(r["step"], r["phase"]) for r in model.metrics if r["kind"] == "eval"]
    assert evals == [(0, "train"), (20, "train"), (40, "train"), (50, "train")]
    episodes = [r for r in model.metrics if r["kind"] == "episode"]
    assert [r["step"] for r in episodes] == [20, 40] and all(r["length"] == 20 for r in episodes)


def test_a_second_transfer_evaluates_from_its_own_step_zero(tmp_path):
    model = MVC(short_env(), seed=0, config=MVCConfig(**TINY))
    model.learn(20)
    for target in ("PendulumXi-Hard-v0", "PendulumXi-Harder-v0"):
        model.set_env(short_env(target))
        model.prepare_transfer()
        model.learn(20, eval_env=short_env(target), eval_every=10, eval_episodes=1)
        evals = [(r["step"], r["phase"], r["env_id"]) for r in model.metrics if r["kind"] == "eval"]
        assert evals == [(step, "transfer", target) for step in (0, 10, 20)]
        model.save(tmp_path / "model")
        model = MVC.load(tmp_path / "model", env=short_env(target))


def test_the_default_eval_env_has_the_physics_set_on_the_training_env():
    def evaluated(env, eval_env=None):
        model = MVC(env, seed=0, config=MVCConfig(**TINY))
        model.learn(1, eval_env=eval_env, eval_every=1, eval_episodes=1)
        return [r["eval_mean"] for r in model.metrics if r["kind"] == "eval"]

    changed = short_env()
    changed.unwrapped.set_xi({"mass": 3.0, "length": 0.5})
    heavy = evaluated(changed)
    assert heavy == evaluated(short_env(), eval_env=short_env(mass=3.0, length=0.5))
    assert heavy != evaluated(short_env())
    # Gravity given as an array is compared as physics, not as a keyword.
    assert evaluated(short_env(gravity=np.array([0.0, 0.0, -10.0]))) == evaluated(short_env())


def test_a_non_box_env_is_refused_with_a_clear_message():
    with pytest.raises(ValueError, match="Box action space"):
        MVC(gym.make("CartPole-v1"))


def test_stochastic_predict_leaves_the_training_noise_alone():
    model = MVC(gym.make("PendulumXi-v0"), seed=0, config=MVCConfig(**TINY))
    model.learn(30)
    noise = model.agent.noise
    x, steps, generator = noise.x.clone(), noise.steps, model.agent.generator.get_state()
    obs = np.zeros((4, 3), dtype=np.float32)
    state = model._predict_generator.get_state()
    quiet = model.predict(obs, deterministic=True)[0]
    model._predict_generator.set_state(state)
    noisy = model.predict(obs, deterministic=False)[0]
    assert not np.array_equal(quiet, noisy)
    assert torch.equal(noise.x, x) and noise.steps == steps
    assert torch.equal(model.agent.generator.get_state(), generator)


def test_noise_decay_counts_random_warm_up_steps():
    model = MVC(gym.make("PendulumXi-v0"), seed=0, config=MVCConfig(**TINY, random_steps=20))
    model.learn(30)
    assert model.agent.noise.steps == 30


def test_the_agent_plans_with_its_action_cost_and_a_trained_agent_can_change_it():
    from mvc_agent.planner import plan_reference

    config = MVCConfig(**TINY, planner_action_cost=0.4, planner_bf16=False, k_initial=3)
    model = MVC(short_env(), seed=0, config=config)
    agent = model.agent
    obs = torch.randn(2, 3, generator=torch.Generator().manual_seed(1))

    def reference(cost):
        return plan_reference(agent.nets, obs, 3, config.gamma, agent.gate, starts=8,
                              action_cost=cost, generator=torch.Generator().manual_seed(5))[0]

    assert torch.allclose(agent.plan(obs, torch.Generator().manual_seed(5)), reference(0.4),
                          atol=1e-5)
    assert not torch.allclose(reference(0.4), reference(0.0), atol=1e-3)
    agent.reconfigure(MVCConfig(**{**vars(config), "planner_action_cost": 0.0}))
    assert torch.allclose(agent.plan(obs, torch.Generator().manual_seed(5)), reference(0.0),
                          atol=1e-5)
    with pytest.raises(ValueError, match="planner_action_cost must lie in"):
        MVCConfig(planner_action_cost=-1.0).validate()


def test_the_agent_plans_with_its_horizon_and_a_trained_agent_can_change_it():
    from mvc_agent.planner import plan_reference

    config = MVCConfig(**TINY, planner_horizon=3, k_initial=2)
    model = MVC(short_env(), seed=0, config=config)
    model.learn(40)
    agent = model.agent
    obs = torch.randn(2, 3, generator=torch.Generator().manual_seed(1))

    def reference(horizon):
        return plan_reference(agent.nets, obs, 2, config.gamma, agent.gate, starts=8,
                              generator=torch.Generator().manual_seed(5), horizon=horizon)[0]

    assert torch.allclose(agent.plan(obs, torch.Generator().manual_seed(5)), reference(3),
                          atol=1e-5)
    assert not torch.allclose(reference(3), reference(1), atol=1e-3)
    agent.reconfigure(MVCConfig(**{**vars(config), "planner_horizon": 1, "planner_bf16": False}))
    assert torch.allclose(agent.plan(obs, torch.Generator().manual_seed(5)), reference(1),
                          atol=1e-5)


def test_greedy_predict_is_a_function_of_the_observation():
    from mvc_agent.loop import evaluation_policy

    model = MVC(short_env(), seed=3, config=MVCConfig(**TINY))
    model.learn(40)
    rng = np.random.default_rng(0)
    o1, o2 = rng.normal(size=(2, 3)).astype(np.float32)
    alone = [model.predict(o1, deterministic=True)[0] for _ in range(2)]
    beside = model.predict(np.stack([o2, o1]), deterministic=True)[0][1]
    np.testing.assert_allclose(alone[0], alone[1], rtol=0, atol=0)
    np.testing.assert_allclose(beside, alone[0], rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(alone[0], evaluation_policy(model.agent, 3)(o1[None])[0], atol=1e-6)
    # SB3's default is deterministic=False: exploration noise, which greedy calls do not see.
    noisy = model.predict(o1)[0]
    assert not np.allclose(noisy, alone[0])
    np.testing.assert_allclose(model.predict(o1, deterministic=True)[0], alone[0], atol=0)


def test_learn_takes_sb3s_signature_and_refuses_what_it_cannot_do():
    from stable_baselines3.common.callbacks import CheckpointCallback
    from stable_baselines3.common.vec_env import DummyVecEnv

    model = MVC(short_env(), seed=0, config=MVCConfig(**TINY))
    model.learn(10, None, 4, "run", False)  # SB3's positional order, log_interval and name unused
    assert model.agent.steps == 10
    with pytest.raises(ValueError, match="SB3's BaseCallback objects are not supported"):
        model.learn(5, callback=CheckpointCallback(10, "/tmp"))
    with pytest.raises(ValueError, match="eval_env is the env MVC trains on"):
        model.learn(5, eval_env=model.get_env(), eval_every=5, eval_episodes=1)
    with pytest.raises(ValueError, match="one gymnasium.Env, not a DummyVecEnv; .*n_envs"):
        model.set_env(DummyVecEnv([short_env]))
    assert model.agent.steps == 10  # nothing ran


def test_set_random_seed_reseeds_everything_a_new_run_would_draw():
    # The noise, the planner's starts and the minibatches all come from the agent's generator:
    # after set_random_seed(2), a seed-1 run draws the noise a seed-2 run draws.
    def noise_after(model):
        model.learn(5)
        return model.agent.noises[0].x.clone()

    reseeded = MVC(short_env(), seed=1, config=MVCConfig(**TINY))
    reseeded.set_random_seed(2)
    assert reseeded.seed == reseeded.run.seed == 2
    seed_1 = noise_after(MVC(short_env(), seed=1, config=MVCConfig(**TINY)))
    seed_2 = noise_after(MVC(short_env(), seed=2, config=MVCConfig(**TINY)))
    assert torch.equal(noise_after(reseeded), seed_2) and not torch.equal(seed_1, seed_2)


def _run_state(model):
    agent = model.agent
    opt = [t for o in agent.optimizers.values() for st in o.state.values() for t in st.values()]
    return ({**agent.nets.state_dict()}, opt, agent.generator.get_state(), agent.replay.obs.clone())


@pytest.mark.parametrize("fields", [
    dict(value_td="cvi", normalise=True, model_updates=2),  # waits before the models' normalisation
    dict(value_td="cvi", value_updates_per_step=3, model_train_every=2),
    dict(value_td="replay", normalise=True, value_n_step=3),  # the value reads no model
    dict(value_td="online"),
    dict(value_td="cvi", normalise=True, model_ensemble=3, disagreement_cost=1.0, k_initial=2),
])
def test_side_by_side_updates_give_the_serial_numbers_to_the_bit(monkeypatch, fields):
    # InvertedPendulum terminates, so f_D trains and the CVI backup reads it too. Each backup is
    # slowed down on the side-by-side run: a models' step that did not wait for the backups
    # would land inside it and change what it reads.
    config = MVCConfig(**{**TINY, "random_steps": 40, **fields})
    serial = MVC(short_env("InvertedPendulumXi-v0", steps=30), seed=3, config=config)
    serial.learn(90)
    side = MVC(short_env("InvertedPendulumXi-v0", steps=30), seed=3, config=config,
               update_threads=2)
    backup = side.agent.cvi_target

    def slow_backup(*args):
        time.sleep(0.002)
        return backup(*args)

    monkeypatch.setattr(side.agent, "cvi_target", slow_backup)
    side.learn(90)
    assert side.agent.terminations_seen == serial.agent.terminations_seen > 0
    (nets_a, opt_a, gen_a, obs_a), (nets_b, opt_b, gen_b, obs_b) = _run_state(serial), _run_state(side)
    assert nets_a.keys() == nets_b.keys()
    assert all(torch.equal(nets_a[k], nets_b[k]) for k in nets_a)
    assert len(opt_a) == len(opt_b) and all(torch.equal(a, b) for a, b in zip(opt_a, opt_b, strict=True))
    assert torch.equal(gen_a, gen_b) and torch.equal(obs_a, obs_b)


def test_update_threads_is_1_or_2():
    model = MVC(short_env(), config=MVCConfig(**TINY))
    assert model.agent.update_threads == 1
    with pytest.raises(ValueError, match="update_threads must be 1 or 2, got 3"):
        MVC(short_env(), config=MVCConfig(**TINY), update_threads=3)


@pytest.mark.parametrize("fused", [False, True])
def test_the_planner_plans_with_the_weights_the_optimisers_left(fused):
    # The planner caches its prepared weights until their version counters move; PyTorch's
    # fused Adam does not move them, so the agent does.
    model = MVC(short_env(), seed=0, config=MVCConfig(**TINY, adam_fused=fused, random_steps=10))
    obs = torch.tensor([[1.0, 0.0, 0.5], [-0.6, 0.8, -2.0]])
    model.agent.plan(obs)  # fills the cache with the untrained weights
    model.learn(40)
    fresh = model.agent._new_planner(model.agent.config)
    for k in (0, 3):
        cached = model.agent.planner.plan(obs, k, 0.99, None, torch.Generator().manual_seed(1))
        built = fresh.plan(obs, k, 0.99, None, torch.Generator().manual_seed(1))
        assert torch.equal(cached[0], built[0]) and torch.equal(cached[1], built[1])
