"""`--device cuda` end to end: planner, training, checkpoints across devices. Skipped without a
GPU (none was available where these were written: they are untested until run on one)."""

import gymnasium as gym
import pytest
import torch

import mvc_envs  # noqa: F401 - registers the Xi ids
from mvc_agent import MVC, MVCConfig
from mvc_agent.planner import plan_reference

pytestmark = pytest.mark.skipif(not torch.cuda.is_available(), reason="needs a CUDA GPU")

SMALL = dict(transition_hidden=[64], reward_hidden=[64], termination_hidden=[64],
             value_hidden=[64], planner_starts=32, model_batch_size=64, value_batch_size=64,
             buffer_size=2000, value_td="replay", model_train_every=5, planner_bf16=False,
             normalise=True)


def test_the_fast_planner_on_cuda_matches_the_reference_on_cpu():
    model = MVC(gym.make("HalfCheetahXi-v0"), seed=0, config=MVCConfig(**SMALL), device="cuda")
    agent = model.agent
    obs = torch.randn(6, 17, device="cuda")
    action, value = agent.planner.plan(obs, 3, 0.99, None, torch.Generator().manual_seed(1))
    agent.nets.cpu()
    ref_action, ref_value = plan_reference(agent.nets, obs.cpu(), 3, 0.99, None, 32, 0.1,
                                           torch.Generator().manual_seed(1))
    torch.testing.assert_close(action.cpu(), ref_action, rtol=1e-4, atol=1e-4)
    torch.testing.assert_close(value.cpu(), ref_value, rtol=1e-4, atol=1e-4)


@pytest.mark.parametrize("normalise", [False, True])
def test_an_ensemble_with_a_disagreement_cost_plans_on_cuda_as_the_reference_on_cpu(normalise):
    config = MVCConfig(**{**SMALL, "normalise": normalise, "model_ensemble": 3,
                          "disagreement_cost": 2.0})
    model = MVC(gym.make("HalfCheetahXi-v0"), seed=0, config=config, device="cuda")
    model.learn(30)
    agent = model.agent
    obs = torch.randn(6, 17, device="cuda")
    action, value = agent.planner.plan(obs, 3, 0.99, None, torch.Generator().manual_seed(1))
    agent.nets.cpu()
    ref_action, ref_value = plan_reference(agent.nets, obs.cpu(), 3, 0.99, None, 32, 0.1,
                                           torch.Generator().manual_seed(1), disagreement_cost=2.0)
    torch.testing.assert_close(action.cpu(), ref_action, rtol=1e-4, atol=1e-4)
    torch.testing.assert_close(value.cpu(), ref_value, rtol=1e-4, atol=1e-4)


@pytest.mark.parametrize("saved_on, loaded_on", [("cuda", "cpu"), ("cpu", "cuda")])
def test_a_checkpoint_moves_between_devices_with_its_policy(tmp_path, saved_on, loaded_on):
    env = gym.make("InvertedPendulumXi-v0", max_episode_steps=50)
    model = MVC(env, seed=3, config=MVCConfig(**SMALL), device=saved_on)
    model.learn(120)
    model.save(tmp_path / "run")
    loaded = MVC.load(tmp_path / "run", env=env, device=loaded_on)
    assert loaded.agent.device.type == loaded_on
    for name, tensor in model.agent.nets.state_dict().items():
        torch.testing.assert_close(loaded.agent.nets.state_dict()[name].cpu(), tensor.cpu())
    obs = torch.randn(4, 4).numpy()
    a = model.agent.plan(obs, torch.Generator().manual_seed(0)).cpu()
    b = loaded.agent.plan(obs, torch.Generator().manual_seed(0)).cpu()
    torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-4)
    loaded.learn(30)  # and it trains on, on its new device
    assert loaded.agent.steps == 150
