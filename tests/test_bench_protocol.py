"""The transfer protocol with a custom agent (by import path), SB3 TD3 and SB3 PPO."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

import mvc_envs
from mvc_bench import run_transfer, runtime, store
from mvc_bench.agents import load_agent, parse_agent_spec, prepare_transfer

torch.set_num_threads(1)
TASK = mvc_envs.suites.load("table2").task("PendulumXi-v0")
SMALL = {"policy_kwargs": {"net_arch": [16, 16]}}


def _xi(variant):
    env = TASK.make(variant)
    xi = env.unwrapped.xi
    env.close()
    return xi


def test_custom_agent_runs_the_whole_protocol_with_the_schema(tmp_path: Path):
    results = run_transfer("tiny_agents:make_tiny_agent", TASK, seeds=[4], source_steps=200,
                           target_steps=200, eval_every=100, eval_episodes=2, out=tmp_path)
    assert results.computed == [("PendulumXi-v0", "tiny_agents:make_tiny_agent", 4, phase)
                                for phase in ("source", "hard", "harder")]
    run_dir = tmp_path / "PendulumXi-v0" / "tiny_agents-make_tiny_agent" / "seed_4"
    record = store.read_json(run_dir / "results.json")
    assert record == results.record("PendulumXi-v0", "tiny_agents:make_tiny_agent", 4)
    assert set(record) == store.RECORD_KEYS
    assert record["agent"] == {"spec": "tiny_agents:make_tiny_agent", "kind": "module",
                               "kwargs": {}}
    assert (record["seed"], record["seeds"], record["suite"]) == (4, [4], None)
    assert record["protocol"] == {"source_steps": 200, "target_steps": 200, "eval_every": 100,
                                  "eval_episodes": 2, "keep_replay_buffer": False,
                                  "torch_threads": 1}
    assert set(record["versions"]) >= {"python", "torch", "gymnasium", "mujoco",
                                       "stable-baselines3"}
    assert record["timing"]["wall_time_s"] > 0
    assert set(record["phases"]) == {"source", "hard", "harder"}
    for phase, env_id in [("source", "PendulumXi-v0"), ("hard", "PendulumXi-Hard-v0"),
                          ("harder", "PendulumXi-Harder-v0")]:
        metrics = store.read_json(run_dir / phase / "metrics.json")
        assert set(metrics) == store.PHASE_KEYS | ({"variant", "transfer"} if phase != "source"
                                                   else set())
        assert metrics["env_id"] == env_id
        assert metrics["timing"]["cpu"] == runtime.cpu()  # which CPU computed the phase
        assert metrics["xi"] == _xi(None if phase == "source" else phase)
        assert [p["step"] for p in metrics["curve"]] == [0, 100, 200]
        for point in metrics["curve"]:
            assert len(point["returns"]) == 2
            assert point["mean"] == pytest.approx(np.mean(point["returns"]), abs=1e-9)
        assert metrics["final_return"] == metrics["curve"][-1]["mean"]
        assert metrics["zero_shot_return"] == metrics["curve"][0]["mean"]
        assert metrics["checkpoint"] == ["model"] and (run_dir / phase / "model").is_file()
        assert store.strip_timing(record["phases"][phase]) == store.strip_timing(
            {k: v for k, v in metrics.items() if k not in ("schema_version", "agent", "seed")})
    assert record["phases"]["harder"]["xi"]["length"] != record["phases"]["source"]["xi"]["length"]
    assert record["phases"]["hard"]["transfer"]["exploration"] == "reset_exploration() called"
    # The agent's own counter: still the source's 200 at the zero-shot point, then restarted.
    assert [p["agent_steps"] for p in record["phases"]["hard"]["curve"]] == [200, 100, 200]
    assert record["source_score"] == record["phases"]["source"]["final_return"]


def _action_gap(model, count):
    """Mean |stored action - the policy's deterministic action| over the first transitions."""
    buffer = model.replay_buffer
    obs = buffer.observations[:count, 0]
    policy_actions = model.policy.scale_action(model.predict(obs, deterministic=True)[0])
    return float(np.mean(np.abs(buffer.actions[:count, 0] - policy_actions)))


def test_td3_after_the_switch_acts_with_its_policy_on_the_target(tmp_path: Path):
    kwargs = {**SMALL, "learning_starts": 150, "buffer_size": 2000,
              "action_noise": {"type": "ou", "sigma": 0.1}}
    results = run_transfer("sb3:TD3", TASK, seeds=[0], source_steps=300, target_steps=100,
                           eval_every=100, eval_episodes=1, out=tmp_path, variants=["harder"],
                           agent_kwargs=kwargs)
    record = results.records[0]
    assert record["phases"]["harder"]["transfer"] == {
        "learning_starts": {"source": 150, "target": 0},
        "replay_buffer": "empty",
        "replay_buffer_size_at_switch": 0,
        "action_noise": "reset (OrnsteinUhlenbeckActionNoise)",
    }
    # Repeat the switch by hand to look inside the model.
    spec = parse_agent_spec("sb3:TD3", kwargs)
    source_ckpt = str(tmp_path / "PendulumXi-v0" / "sb3-TD3" / "seed_0" / "source" / "model")
    model = load_agent(spec, source_ckpt, TASK.make("harder"), seed=0)
    # Loaded with the spec's settings (its noise among them); then the switch resets the noise.
    assert model.learning_starts == 150 and model.action_noise._sigma == pytest.approx([0.1])
    model.action_noise.noise_prev[:] = 0.7  # as after some steps
    prepare_transfer(model, spec, TASK.make("harder"), 0, None)
    assert model.get_env().get_attr("xi")[0] == _xi("harder") != _xi(None)
    assert model.learning_starts == 0 and model.replay_buffer.size() == 0
    np.testing.assert_array_equal(model.action_noise.noise_prev, 0.0)
    model.learn(60)
    assert _action_gap(model, 60) < 0.3
    # The pitfall, for contrast: keeping learning_starts makes the first target steps uniform.
    pitfall = load_agent(spec, source_ckpt, TASK.make("harder"), seed=0)
    pitfall.learn(60)
    assert _action_gap(pitfall, 60) > 0.45


def test_ppo_after_the_switch_has_its_exploration_reset(tmp_path: Path):
    kwargs = {**SMALL, "n_steps": 64, "batch_size": 32, "n_epochs": 2}
    results = run_transfer("sb3:PPO", TASK, seeds=[1], source_steps=128, target_steps=128,
                           eval_every=64, eval_episodes=1, out=tmp_path, variants=["hard"],
                           agent_kwargs=kwargs)
    hard = results.records[0]["phases"]["hard"]
    assert hard["transfer"] == {"policy_log_std": "reset to 0.0",
                                "replay_buffer": "none (on-policy)"}
    assert [p["agent_steps"] for p in hard["curve"]] == [128, 64, 128]
    spec = parse_agent_spec("sb3:PPO", kwargs)
    source_ckpt = str(tmp_path / "PendulumXi-v0" / "sb3-PPO" / "seed_1" / "source" / "model")
    model = load_agent(spec, source_ckpt, TASK.make("hard"), seed=1)
    assert torch.all(model.policy.log_std != 0.0)
    prepare_transfer(model, spec, TASK.make("hard"), 1, None)
    assert torch.all(model.policy.log_std == 0.0)
    assert model.get_env().get_attr("xi")[0] == _xi("hard") != _xi(None)


def test_an_agent_that_stopped_early_on_ctrl_c_stops_the_bench():
    """MVC finishes its episode on Ctrl-C and returns from learn early, marking itself
    interrupted: the bench must stop rather than count the short chunk as whole."""
    from mvc_bench.protocol import _learn

    class Stopped:
        interrupted = False

        def learn(self, total_timesteps, reset_num_timesteps=True):
            self.interrupted = True

    with pytest.raises(KeyboardInterrupt):
        _learn(Stopped(), 10, first=True)

    class Finished(Stopped):
        def learn(self, total_timesteps, reset_num_timesteps=True):
            self.steps = total_timesteps

    agent = Finished()
    _learn(agent, 10, first=True)
    assert agent.steps == 10


@pytest.mark.parametrize("keep", [False, True], ids=["empty", "kept"])
def test_mvc_fine_tunes_with_the_source_buffer_only_when_asked(tmp_path: Path, keep):
    tiny = {"transition_hidden": [16], "reward_hidden": [16], "termination_hidden": [16],
            "value_hidden": [16], "planner_starts": 8, "model_batch_size": 16,
            "value_batch_size": 16, "buffer_size": 1000, "transfer_k": 0}
    results = run_transfer("mvc", TASK, seeds=[0], source_steps=200, target_steps=100,
                           eval_every=100, eval_episodes=1, out=tmp_path, variants=["hard"],
                           agent_kwargs=tiny, keep_replay_buffer=keep)
    transfer = results.records[0]["phases"]["hard"]["transfer"]
    assert transfer["replay_buffer"] == ("kept from source" if keep else "empty")
    assert transfer["replay_buffer_size_at_switch"] == (200 if keep else 0)
    source = tmp_path / "PendulumXi-v0" / "mvc" / "seed_0" / "source"
    assert (source / store.REPLAY_BUFFER).is_file() == keep


def test_source_from_keeps_the_earlier_runs_buffer_and_refuses_a_run_without_one(tmp_path: Path):
    tiny = {"transition_hidden": [16], "reward_hidden": [16], "termination_hidden": [16],
            "value_hidden": [16], "planner_starts": 8, "model_batch_size": 16,
            "value_batch_size": 16, "buffer_size": 1000, "transfer_k": 0}
    common = dict(seeds=[0], target_steps=100, eval_every=100, eval_episodes=1, variants=["hard"],
                  agent_kwargs=tiny, keep_replay_buffer=True)
    run_transfer("mvc", TASK, source_steps=200, out=tmp_path / "a", **common)
    results = run_transfer("mvc", TASK, source_steps=200, out=tmp_path / "b",
                           source_from=tmp_path / "a", **common)
    transfer = results.records[0]["phases"]["hard"]["transfer"]
    assert transfer["replay_buffer"] == "kept from source"
    assert transfer["replay_buffer_size_at_switch"] == 200
    source = Path("PendulumXi-v0") / "mvc" / "seed_0" / "source" / store.REPLAY_BUFFER
    assert (tmp_path / "b" / source).read_bytes() == (tmp_path / "a" / source).read_bytes()
    (tmp_path / "a" / source).unlink()
    with pytest.raises(ValueError, match="--keep-buffer with --source-from: .* has no "
                                         "replay_buffer.pkl"):
        run_transfer("mvc", TASK, source_steps=200, out=tmp_path / "c", source_from=tmp_path / "a",
                     **common)


def test_an_agent_that_takes_more_steps_than_a_chunk_is_refused():
    """An agent stepping in units the spec checks cannot see (ARS's batches of episodes) would be
    charged the steps it was asked for, not those it took."""
    from mvc_bench.protocol import _learn

    class Batches:
        num_timesteps = 0

        def learn(self, total_timesteps, reset_num_timesteps=True):
            if reset_num_timesteps:
                self.num_timesteps = 0
            while total_timesteps > 0:  # whole batches of 16 steps
                self.num_timesteps += 16
                total_timesteps -= 16

    agent = Batches()
    _learn(agent, 32, first=True)
    _learn(agent, 16, first=False)
    assert agent.num_timesteps == 48
    with pytest.raises(ValueError, match=r"Batches.learn\(10\) took 16 env steps"):
        _learn(agent, 10, first=False)


def test_a_bench_without_source_steps_needs_a_source_run(tmp_path: Path):
    with pytest.raises(ValueError, match="source_steps is 0 but no source_from is given"):
        run_transfer("tiny_agents:make_tiny_agent", TASK, seeds=[0], source_steps=0,
                     target_steps=100, eval_every=100, eval_episodes=1, out=tmp_path)
    assert list(tmp_path.iterdir()) == []  # refused before anything was written
