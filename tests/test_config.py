"""MVCConfig validation: every field's type and range, from the dataclass itself, and the CLI's
one red line for a bad YAML config."""

from __future__ import annotations

import dataclasses
import typing

import pytest
import torch
from gymnasium import spaces
from typer.testing import CliRunner

from mvc_agent import MVCConfig, load_config, preset_names
from mvc_agent.config import _describe
from mvc_cli import app

FIELDS = dataclasses.fields(MVCConfig)
HINTS = typing.get_type_hints(MVCConfig)


def wrong_type(annotation) -> object:
    """A value no field of this annotation takes: a number for a string, a string otherwise."""
    return 5 if annotation is str else "abc"


def test_defaults_and_presets_validate():
    MVCConfig().validate()
    for name in preset_names():
        load_config(name)


def test_the_paper_preset_is_the_defaults_and_holds_the_papers_values():
    paper = load_config("paper")
    assert paper == MVCConfig()
    expected = {
        "gamma": 0.99, "transition_hidden": [512, 512], "reward_hidden": [512, 512],
        "termination_hidden": [512, 512], "value_hidden": [256, 256, 128, 128],
        "model_lr": 1e-3, "value_lr": 1e-4, "tau": 0.001, "value_td": "online",
        "value_updates_per_step": 2, "model_train_every": 40, "model_updates": 2,
        "model_batch_size": 512, "buffer_size": 1_000_000, "planner_starts": 200,
        "planner_lr": 0.1, "k_initial": 0, "k_increase_every": 150_000, "k_max": 10,
        "transfer_k": 10, "termination": "auto", "noise_sigma": 0.15,
        "noise_decay_steps": 1_000_000, "planner_horizon": 1, "value_n_step": 1,
        "value_expectile": 0.5, "normalise": False, "n_envs": 1}
    assert {name: getattr(paper, name) for name in expected} == expected


def test_the_short_run_presets_change_only_what_they_document():
    paper = load_config("paper")
    short = dataclasses.replace(paper, value_td="replay", value_batch_size=256, value_lr=1e-3,
                                tau=0.005, noise_decay_steps=8000, buffer_size=100_000)
    assert load_config("pendulum-short") == short
    assert load_config("halfcheetah") == dataclasses.replace(
        short, normalise=True, model_train_every=1, model_updates=1, random_steps=1000,
        k_initial=3, transfer_k=3, noise_decay_steps=1000000)


@pytest.mark.parametrize("field", FIELDS, ids=[f.name for f in FIELDS])
def test_a_wrong_type_names_the_field_the_type_and_the_value(field):
    value = wrong_type(HINTS[field.name])
    with pytest.raises(ValueError) as info:
        MVCConfig(**{field.name: value}).validate()
    assert str(info.value) == (f"config field {field.name} must be {_describe(HINTS[field.name])}, "
                               f"got {value!r} ({type(value).__name__})")


@pytest.mark.parametrize("field", FIELDS, ids=[f.name for f in FIELDS])
def test_a_yaml_with_a_wrong_type_is_exit_2_without_a_traceback(field, tmp_path):
    value = wrong_type(HINTS[field.name])
    path = tmp_path / "bad.yaml"
    path.write_text(f"{field.name}: {value}\n")
    result = CliRunner().invoke(app, ["train", "--env", "PendulumXi-v0", "--steps", "5", "--config",
                                      str(path), "--out", str(tmp_path / "run")], env={"COLUMNS": "200"})
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output and isinstance(result.exception, SystemExit)
    assert f"config field {field.name} must be {_describe(HINTS[field.name])}" in " ".join(
        result.stderr.split())
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize(("values", "message"), [
    ({"transition_hidden": 512}, "transition_hidden must be a list of integers, got 512 (int)"),
    ({"gamma": "abc"}, "gamma must be a number, got 'abc' (str)"),
    ({"planner_bf16": 1}, "planner_bf16 must be true or false or one of 'auto', got 1 (int)"),
    ({"planner_bf16": "on"}, "planner_bf16 must be true or false or one of 'auto', got 'on'"),
    ({"k_max": 2.0}, "k_max must be an integer, got 2.0 (float)"),
    ({"value_hidden": [16, True]}, "value_hidden must be a list of integers"),
    ({"value_hidden": []}, "value_hidden must be a non-empty list of positive sizes"),
    ({"gamma": 1.5}, "gamma must lie in [0, 1], got 1.5"),
    ({"tau": 0}, "tau must lie in (0, 1], got 0"),
    ({"planner_starts": 0}, "planner_starts must lie in (0, inf), got 0"),
    ({"model_lr": float("nan")}, "model_lr must be a finite number, got nan"),
    ({"noise_sigma": -0.1}, "noise_sigma must lie in [0, inf), got -0.1"),
    ({"random_steps": -1}, "random_steps must lie in [0, inf), got -1"),
    ({"value_td": "offline"}, "value_td must be one of 'online', 'replay', 'cvi', got 'offline'"),
    ({"termination": "maybe"}, "termination must be one of 'auto', 'on', 'off', got 'maybe'"),
    ({"value_n_step": 0}, "value_n_step must lie in (0, inf), got 0"),
    ({"value_n_step": 3, "value_td": "online"},
     "value_n_step > 1 needs value_td 'replay', got value_n_step 3 with value_td 'online'"),
])
def test_values_out_of_range_are_refused(values, message):
    with pytest.raises(ValueError, match="config field " + __import__("re").escape(message)):
        MVCConfig(**values).validate()


def test_integers_are_numbers_but_booleans_are_not():
    assert MVCConfig(tau=1, gamma=1).validate().tau == 1
    with pytest.raises(ValueError, match="gamma must be a number, got True"):
        MVCConfig(gamma=True).validate()


def test_a_field_added_later_is_validated_from_its_annotation():
    @dataclasses.dataclass
    class Extended(MVCConfig):
        widths: list[float] = dataclasses.field(default_factory=lambda: [0.5])
        mode: typing.Literal["a", "b"] = "a"
        offset: float = -1.0  # a negative default: any finite value

    Extended().validate()
    Extended(offset=-7.5).validate()
    with pytest.raises(ValueError, match=r"widths must be a list of numbers, got \['x'\]"):
        Extended(widths=["x"]).validate()
    with pytest.raises(ValueError, match="mode must be one of 'a', 'b', got 'c'"):
        Extended(mode="c").validate()
    with pytest.raises(ValueError, match="offset must be a finite number"):
        Extended(offset=float("inf")).validate()


def test_a_chain_of_bases_that_comes_back_is_a_value_error(tmp_path):
    (tmp_path / "a.yaml").write_text(f"base: {tmp_path / 'b.yaml'}\ntau: 0.01\n")
    (tmp_path / "b.yaml").write_text(f"base: {tmp_path / 'a.yaml'}\n")
    (tmp_path / "self.yaml").write_text(f"base: {tmp_path / 'self.yaml'}\n")
    with pytest.raises(ValueError, match="leads back to itself .*a.yaml -> .*b.yaml -> .*a.yaml"):
        load_config(str(tmp_path / "a.yaml"))
    with pytest.raises(ValueError, match="leads back to itself"):
        load_config(str(tmp_path / "self.yaml"))
    # A chain that does not come back loads: a file on a file on a preset.
    (tmp_path / "c.yaml").write_text("base: pendulum\ntau: 0.02\n")
    (tmp_path / "d.yaml").write_text(f"base: {tmp_path / 'c.yaml'}\nvalue_lr: 0.002\n")
    cfg = load_config(str(tmp_path / "d.yaml"))
    assert (cfg.tau, cfg.value_lr, cfg.value_td) == (0.02, 0.002, load_config("pendulum").value_td)


def test_a_bad_base_is_a_value_error(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("base: 5\n")
    with pytest.raises(ValueError, match="base must be a preset name"):
        load_config(str(path))


def test_task_presets_hold_the_levers_they_document():
    base = load_config("pendulum-short")
    assert load_config("pendulum") == dataclasses.replace(
        base, value_td="cvi", value_batch_size=64, cvi_actions=8, model_train_every=1,
        model_updates=1, transition_hidden=[256, 256], reward_hidden=[256, 256],
        termination_hidden=[256, 256], transfer_k=0)
    assert load_config("invertedpendulum") == dataclasses.replace(
        base, normalise=True, model_train_every=1, model_updates=1, random_steps=1000,
        transfer_k=3, value_lr=3e-4, noise_decay_steps=1_000_000, value_n_step=10)
    assert load_config("reacher") == dataclasses.replace(
        load_config("invertedpendulum"), value_td="cvi", value_batch_size=64, cvi_actions=8,
        value_lr=1e-3, noise_decay_steps=8000, value_n_step=1)
    assert load_config("inverteddoublependulum") == dataclasses.replace(
        load_config("invertedpendulum"), value_n_step=1)


def test_planner_bf16_auto_follows_the_cpus_amx(monkeypatch):
    from mvc_agent.agent import MVCAgent
    from mvc_agent.config import resolve_bf16

    assert MVCConfig().planner_bf16 == "auto"
    assert (resolve_bf16(True), resolve_bf16(False)) == (True, False)
    for amx in (True, False):
        monkeypatch.setattr(torch.cpu, "_is_amx_tile_supported", lambda amx=amx: amx)
        assert resolve_bf16("auto", "cpu") is amx
        agent = MVCAgent(spaces.Box(-1, 1, (3,)), spaces.Box(-1, 1, (1,)), MVCConfig())
        assert agent.planner.bf16 is amx
        agent.reconfigure(MVCConfig(planner_bf16=not amx))
        assert agent.planner.bf16 is (not amx)
    if not torch.cuda.is_available():
        assert resolve_bf16("auto", "cuda") is False
