"""Training on several envs side by side (`n_envs`): Stable-Baselines3's round semantics, the
episodes each env plays, one noise process per env, checkpoints, and refusals."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from tiny_agents import TINY_MVC

import mvc_envs  # noqa: F401 - registers the Xi ids
from mvc_agent import MVC, MVCConfig
from mvc_agent.loop import TRAIN_STREAM, derived_seed

torch.set_num_threads(1)

TINY = dict(TINY_MVC, value_updates_per_step=2, model_train_every=8, model_updates=1)


def adam_steps(optimizer: torch.optim.Optimizer) -> int:
    """How many updates an Adam optimiser has taken."""
    return int(next(iter(optimizer.state.values()))["step"])


@pytest.mark.parametrize("n_envs, value_updates", [(1, 80), (4, 20)])
def test_each_round_steps_every_env_once_then_does_one_steps_updates(n_envs, value_updates):
    model = MVC(gym.make("PendulumXi-v0", max_episode_steps=10), seed=5,
                config=MVCConfig(**TINY, n_envs=n_envs, noise_decay_steps=80))
    model.learn(40)
    agent = model.agent
    assert agent.steps == model.num_timesteps == len(agent.replay) == 40
    assert adam_steps(agent.optimizers["value"]) == value_updates  # 2 per round
    # Model training counts env steps: a multiple of 8 is crossed 5 times in 40 steps.
    assert adam_steps(agent.optimizers["transition"]) == 5
    # So does the noise's decay: halfway through 80 env steps, each process is at scale 0.55.
    assert [noise.steps for noise in agent.noises] == [40] * n_envs
    assert [noise.scale for noise in agent.noises] == pytest.approx([0.55] * n_envs)
    episodes = [r for r in model.metrics if r["kind"] == "episode"]
    assert len(episodes) == 4 and all(r["length"] == 10 for r in episodes)


def test_envs_play_distinct_seeded_episodes_stored_in_env_order():
    model = MVC(gym.make("PendulumXi-v0", max_episode_steps=10), seed=5,
                config=MVCConfig(**TINY, n_envs=3))
    model.learn(60)
    obs = model.agent.replay.state_dict()["obs"]
    # Round r stores rows 3r, 3r+1, 3r+2; episodes 0-2 start in round 0, episodes 3-5 in round 10.
    for index, row in ((0, 0), (1, 1), (2, 2), (3, 30), (4, 31), (5, 32)):
        start, _ = gym.make("PendulumXi-v0").reset(seed=derived_seed(5, TRAIN_STREAM, index))
        np.testing.assert_allclose(obs[row].numpy(), start, rtol=1e-6)
    assert model.run.episodes == 6
    assert len({tuple(model.envs[i].unwrapped.data.qpos) for i in range(3)}) == 3


def test_each_env_explores_with_its_own_noise_process_and_a_checkpoint_keeps_them(tmp_path):
    model = MVC(gym.make("PendulumXi-v0", max_episode_steps=50), seed=1,
                config=MVCConfig(**TINY, n_envs=2))
    model.learn(30)
    first, second = (noise.x.clone() for noise in model.agent.noises)
    assert not torch.equal(first, second)
    model.save(tmp_path / "run")
    loaded = MVC.load(tmp_path / "run", env=gym.make("PendulumXi-v0", max_episode_steps=50))
    assert all(torch.equal(n.x, x) for n, x in zip(loaded.agent.noises, (first, second), strict=True))
    assert len(loaded.envs) == 2 and loaded.config.n_envs == 2


def test_n_envs_is_checked_and_needs_an_env_that_can_be_copied():
    with pytest.raises(ValueError, match="n_envs"):
        MVCConfig(n_envs=0).validate()
    from mvc_envs.pendulum import PendulumXiEnv

    with pytest.raises(ValueError, match="n_envs = 2 needs copies of the env"):
        MVC(PendulumXiEnv(), config=MVCConfig(**TINY, n_envs=2))


def test_more_envs_after_training_join_the_noise_decay_where_it_is():
    model = MVC(gym.make("PendulumXi-v0", max_episode_steps=10), seed=2,
                config=MVCConfig(**TINY, noise_decay_steps=80))
    model.learn(20)
    model.agent.reconfigure(MVCConfig(**TINY, noise_decay_steps=80, n_envs=3))
    assert [noise.steps for noise in model.agent.noises] == [20, 20, 20]
    assert [torch.count_nonzero(noise.x).item() for noise in model.agent.noises[1:]] == [0, 0]
