"""`mvc envs` and `mvc suite` through Typer's runner."""

import json

from typer.testing import CliRunner

from cli import app

runner = CliRunner()


def test_envs_lists_every_env_with_its_variants():
    result = runner.invoke(app, ["envs"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    for env_id in ("PendulumXi-v0", "ReacherXi-v0", "InvertedPendulumXi-v0", "InvertedDoublePendulumXi-v0",
                   "HalfCheetahXi-v0", "HalfCheetahXi-Harder-v0"):
        assert env_id in result.output
    assert "variant PendulumXi-Harder-v0: mass=2, length=2" in result.output
    assert "variant HopperXi-GravityHalf-v0: gravity=-4.905" in result.output
    assert "refused: friction (every geom has condim 1" in result.output  # Pusher


def test_envs_shows_a_new_env_with_its_physics_table():
    result = runner.invoke(app, ["envs", "HumanoidXi-v0"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "reproduces Humanoid-v5" in result.output
    assert "length of both shins" in result.output and "right_shin 0.3" in result.output


def test_envs_json_gives_resolved_and_default_xi():
    result = runner.invoke(app, ["envs", "PendulumXi-v0", "--xi", "mass=2", "--json"])
    assert result.exit_code == 0, result.output
    [info] = json.loads(result.output)
    assert info["xi"]["mass"] == {"rod": 2.0} and info["default_xi"]["mass"] == {"rod": 1.0}
    assert info["reference"] == "Pendulum-v1"


def test_suite_table_reads_the_file():
    result = runner.invoke(app, ["suite", "table2"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "damping.bthigh=12" in result.output and "density.body1=2000" in result.output


def test_bad_input_is_one_line_exit_2():
    for args, message in [
        (["envs", "Nope-v0"], "Nope"),
        (["envs", "PendulumXi-v0", "--xi", "mass=-1"], "mass must be > 0"),
        (["envs", "PendulumXi-v0", "--xi", "mass"], "bad xi assignment"),
        (["envs", "Pendulum-v1"], "not an mvc_envs env"),
        (["suite", "table9"], "unknown suite 'table9'"),
    ]:
        result = runner.invoke(app, args)
        assert result.exit_code == 2, (args, result.output)
        assert message in result.output
        assert "Traceback" not in result.output
