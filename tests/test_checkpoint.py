"""Checkpoints: exact round trips, exact resume, and refusal of broken, foreign or unsafe files."""

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from tiny_agents import TINY_MVC

import mvc_envs  # noqa: F401 - registers the Xi ids
from mvc_agent import MVC, CheckpointError, MVCConfig
from mvc_agent import checkpoint as ckpt

torch.set_num_threads(1)

TINY = MVCConfig(**TINY_MVC, model_train_every=10, transfer_k=2)


def env(steps=20):
    return gym.make("PendulumXi-v0", max_episode_steps=steps)


def params(model):
    return {k: v.clone() for k, v in model.agent.nets.state_dict().items()}


def trained(tmp_path: Path, steps=30, save_replay=True) -> tuple[MVC, Path]:
    model = MVC(env(), seed=3, config=TINY, save_replay=save_replay)
    model.learn(steps)
    return model, model.save(tmp_path / "run")


def test_save_then_load_gives_identical_parameters_and_actions(tmp_path):
    model, path = trained(tmp_path)
    loaded = MVC.load(path, env=env())
    for name, value in params(model).items():
        assert torch.equal(value, loaded.agent.nets.state_dict()[name]), name
    obs = np.random.default_rng(0).normal(size=(5, 3)).astype(np.float32)
    # Same planner generator state on both sides: same starts, so bit-identical actions.
    state = torch.Generator().manual_seed(11).get_state()
    for m in (model, loaded):
        m._predict_generator.set_state(state)
    assert np.array_equal(model.predict(obs)[0], loaded.predict(obs)[0])  # with noise
    assert np.array_equal(model.predict(obs, deterministic=True)[0],
                          loaded.predict(obs, deterministic=True)[0])
    assert loaded.agent.steps == 30 and loaded.run.episodes == 1
    assert len(loaded.agent.replay) == 30
    assert torch.equal(loaded.agent.replay.obs[:30], model.agent.replay.obs[:30])
    manifest = json.loads((path / "checkpoint.json").read_text())
    assert manifest["env_id"] == "PendulumXi-v0" and manifest["xi"]["mass"] == {"rod": 1.0}
    assert manifest["format_version"] == ckpt.FORMAT_VERSION
    assert torch.__version__.startswith(manifest["versions"]["torch"])
    rows = (path / "metrics.csv").read_text().splitlines()
    assert rows[0].startswith("kind,phase,step") and rows[1].startswith("episode,train,20,")


@pytest.mark.parametrize("fields", [{}, {"normalise": True}, {"adam_fused": True}],
                         ids=["raw", "normalised", "fused-adam"])
def test_resumed_run_continues_counters_and_replay_exactly(tmp_path, fields):
    config = MVCConfig.from_dict(fields, TINY)
    straight = MVC(env(), seed=5, config=config)
    fused = True if fields.get("adam_fused") else None  # torch's `fused` default is None
    straight.learn(60)
    first = MVC(env(), seed=5, config=config, save_replay=True)
    first.learn(40)  # stops at an episode boundary (episodes of 20 steps)
    path = first.save(tmp_path / "half")
    resumed = MVC.load(path, env=env())
    resumed.learn(20, reset_num_timesteps=False)
    for agent in (straight.agent, resumed.agent):
        assert all(opt.defaults["fused"] is fused for opt in agent.optimizers.values())
    for name, value in params(straight).items():
        assert torch.equal(value, resumed.agent.nets.state_dict()[name]), name
    a, b = straight.agent.replay, resumed.agent.replay
    assert len(a) == len(b) == 60 and torch.equal(a.obs[:60], b.obs[:60])
    assert torch.equal(a.action[:60], b.action[:60]) and torch.equal(a.reward[:60], b.reward[:60])
    assert resumed.agent.total_steps == resumed.num_timesteps == 60
    assert [r["return"] for r in straight.metrics] == [r["return"] for r in resumed.metrics]


def test_buffer_is_left_out_unless_asked_for(tmp_path):
    _, path = trained(tmp_path, save_replay=False)
    assert not list(path.glob("replay-*.pt"))
    assert len(MVC.load(path, env=env()).agent.replay) == 0


def test_resave_replaces_files_and_leaves_no_stale_data(tmp_path):
    model, path = trained(tmp_path)
    model.learn(10, reset_num_timesteps=False)
    model.save(path)
    assert len(list(path.glob("state-*.pt"))) == 1 and len(list(path.glob("replay-*.pt"))) == 1
    assert not list(path.glob(".*tmp"))
    assert MVC.load(path).agent.steps == 40


def test_an_interrupted_save_leaves_the_previous_checkpoint_whole(tmp_path, monkeypatch):
    model, path = trained(tmp_path)
    model.learn(10, reset_num_timesteps=False)
    real_replace = ckpt.os.replace

    def crash_at_manifest(src, dst):
        if Path(dst).name == ckpt.MANIFEST:
            raise KeyboardInterrupt  # killed between writing the data and the manifest
        real_replace(src, dst)

    monkeypatch.setattr(ckpt.os, "replace", crash_at_manifest)
    with pytest.raises(KeyboardInterrupt):
        model.save(path)
    monkeypatch.undo()
    assert MVC.load(path).agent.steps == 30


def test_truncated_state_file_is_refused(tmp_path):
    _, path = trained(tmp_path)
    state = next(path.glob("state-*.pt"))
    state.write_bytes(state.read_bytes()[:1000])
    with pytest.raises(CheckpointError, match="truncated or was modified"):
        MVC.load(path)


def test_tampered_manifest_and_foreign_directories_are_refused(tmp_path):
    _, path = trained(tmp_path)
    manifest = json.loads((path / "checkpoint.json").read_text())
    (path / "checkpoint.json").write_text(json.dumps(dict(manifest, format_version=99)))
    with pytest.raises(CheckpointError, match="format version 99"):
        MVC.load(path)
    (path / "checkpoint.json").write_text("{not json")
    with pytest.raises(CheckpointError, match="corrupt"):
        MVC.load(path)
    (tmp_path / "empty").mkdir()
    with pytest.raises(CheckpointError, match="not an MVC checkpoint"):
        MVC.load(tmp_path / "empty")
    with pytest.raises(CheckpointError, match="does not exist"):
        MVC.load(tmp_path / "nowhere")


class Payload:
    """Unpickling this would create a file: the proof that code ran."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


def test_a_pickled_payload_is_not_executed(tmp_path):
    _, path = trained(tmp_path)
    marker = tmp_path / "pwned"
    state = next(path.glob("state-*.pt"))
    torch.save({"networks": Payload(marker)}, state)
    # Make the hash match, so only weights_only=True stands between the file and execution.
    manifest = json.loads((path / "checkpoint.json").read_text())
    manifest["files"][state.name] = ckpt._sha256(state)
    (path / "checkpoint.json").write_text(json.dumps(manifest))
    with pytest.raises(CheckpointError, match="refused to load"):
        MVC.load(path)
    assert not marker.exists()


def test_an_env_whose_spaces_do_not_fit_is_refused(tmp_path):
    _, path = trained(tmp_path)
    with pytest.raises(CheckpointError, match="observations of shape"):
        MVC.load(path, env=gym.make("InvertedPendulumXi-v0"))
    with pytest.raises(CheckpointError, match="actions"):
        MVC.load(path, env=gym.wrappers.RescaleAction(env(), np.float32(-1.0), np.float32(1.0)))


def test_a_loaded_agent_takes_new_planner_and_value_settings_but_not_new_shapes(tmp_path):
    from dataclasses import replace

    _, path = trained(tmp_path)
    same = MVC.load(path, env=env(), config=TINY)  # the checkpoint's own config: a no-op
    retuned = MVC.load(path, env=env(), config=replace(TINY, transfer_k=5, planner_starts=3,
                                                       value_td="online", value_expectile=0.7))
    for m in (same, retuned):
        m.prepare_transfer()
    assert (same.agent.k, same.agent.planner.starts) == (2, 8)
    assert (retuned.agent.k, retuned.agent.planner.starts) == (5, 3)
    # value_td online: a value update reads the current transition only, not a replay batch.
    state = retuned.agent.generator.get_state()
    retuned.agent.observe(np.zeros(3), np.zeros(1), -1.0, np.zeros(3), False)
    assert torch.equal(retuned.agent.generator.get_state(), state)  # no replay sample was drawn
    state = same.agent.generator.get_state()
    same.agent.observe(np.zeros(3), np.zeros(1), -1.0, np.zeros(3), False)
    assert not torch.equal(same.agent.generator.get_state(), state)  # value_td replay samples
    saved = retuned.save(tmp_path / "retuned")
    loaded = MVC.load(saved).agent.config
    assert (loaded.transfer_k, loaded.value_expectile) == (5, 0.7)
    with pytest.raises(ValueError, match=r"cannot change value_hidden \(agent: \[16\], asked: "
                                         r"\[32\]\); fields it can change: transfer_k"):
        MVC.load(path, env=env(), config=replace(TINY, value_hidden=[32]))


def test_a_loaded_agent_takes_a_new_model_training_schedule(tmp_path):
    from dataclasses import replace

    def model_steps(model):
        state = model.agent.optimizers["transition"].state
        return int(next(iter(state.values()))["step"])

    _, path = trained(tmp_path)  # TINY: 1 model update every 10 env steps
    retuned = MVC.load(path, env=env(), config=replace(TINY, model_train_every=1, model_updates=3))
    same = MVC.load(path, env=env())
    for m, expected in ((retuned, 3), (same, 0)):
        before = model_steps(m)
        m.agent.steps = 1  # the next step crosses a multiple of 1, not of 10
        m.agent.observe(np.zeros(3), np.zeros(1), -1.0, np.zeros(3), False)
        assert model_steps(m) - before == expected


def test_the_replay_buffer_alone_round_trips_into_a_transferred_agent(tmp_path):
    model, _ = trained(tmp_path, steps=30, save_replay=False)
    model.save_replay_buffer(tmp_path / "buffer.pt")
    other = MVC(env(), seed=4, config=TINY)
    other.prepare_transfer()
    assert len(other.agent.replay) == 0
    other.load_replay_buffer(tmp_path / "buffer.pt")
    saved, loaded = model.agent.replay.state_dict(), other.agent.replay.state_dict()
    assert loaded["size"] == 30 and loaded.keys() == saved.keys()
    for name, value in saved.items():
        assert torch.equal(torch.as_tensor(loaded[name]), torch.as_tensor(value)), name


def test_a_replay_buffer_file_that_does_not_fit_is_refused(tmp_path):
    model, _ = trained(tmp_path, steps=30, save_replay=False)
    model.save_replay_buffer(tmp_path / "buffer.pt")
    cart = MVC(gym.make("InvertedPendulumXi-v0"), seed=0, config=TINY)
    with pytest.raises(CheckpointError, match=r"sizes \(3, 1\); this agent's are \(4, 1\)"):
        cart.load_replay_buffer(tmp_path / "buffer.pt")
    with pytest.raises(CheckpointError, match="does not exist"):
        cart.load_replay_buffer(tmp_path / "nothing.pt")
    torch.save({"obs": torch.zeros(2)}, tmp_path / "foreign.pt")
    with pytest.raises(CheckpointError, match="is not an MVC replay buffer"):
        cart.load_replay_buffer(tmp_path / "foreign.pt")
    assert len(cart.agent.replay) == 0


def test_a_save_removes_only_the_files_of_earlier_saves(tmp_path):
    model = MVC(gym.make("PendulumXi-v0", max_episode_steps=20), seed=0, config=TINY)
    model.learn(20)
    run = tmp_path / "run"
    run.mkdir()
    mine = [run / "replay_buffer.pt", run / "notes.pt", run / ".state-cut.pt.0123abcd.tmp.keep"]
    for path in mine:
        path.write_bytes(b"mine")
    model.save_replay = True
    model.save(run)
    first = set(p.name for p in run.iterdir())
    (run / ".state-0000000020-deadbeef.pt.0a1b2c3d.tmp").write_bytes(b"cut short")  # a crash
    model.learn(20)
    model.save(run)
    after = set(p.name for p in run.iterdir())
    assert all(path.read_bytes() == b"mine" for path in mine)  # not ours: kept
    assert not any(name.endswith(".tmp") for name in after)
    ours = {n for n in after if n.startswith(("state-", "replay-"))}
    assert len(ours) == 2 and ours.isdisjoint(first)  # the earlier save's files are gone
