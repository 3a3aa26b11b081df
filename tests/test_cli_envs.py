"""`mvc envs` and `mvc suite` through Typer's runner."""

import json

from typer.testing import CliRunner

from mvc_cli import app

runner = CliRunner()


def test_envs_is_a_compact_list_by_default():
    result = runner.invoke(app, ["envs"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    cheetah = next(line for line in lines if line.startswith("HalfCheetahXi-v0 "))
    assert cheetah.split() == ["HalfCheetahXi-v0", "gravity,", "mass,", "damping,",
                               "density,", "friction", "Hard,", "Harder,", "GravityHalf,", "GravityDouble,",
                               "FrictionHalf,", "FrictionDouble", "yes"]
    assert next(line for line in lines if line.startswith("dmc/CheetahRunXi-v0 ")).split()[-1] == "-"
    assert len(lines) < 50  # one line an env (42), not some 700 lines of tables
    assert "`mvc envs ID` shows one env's parameters" in " ".join(result.output.split())


def test_envs_details_lists_every_env_with_its_variants():
    result = runner.invoke(app, ["envs", "--details"], env={"COLUMNS": "200"})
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
    assert "length of both shins" in result.output
    assert "0.277128 to 0.340147 (8 entries, total 2.38881)" in result.output  # compact mapping cell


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


def _at_80(*args: str) -> str:
    result = runner.invoke(app, list(args), env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    assert max(len(line) for line in result.output.splitlines()) <= 80
    assert "…" not in result.output  # rich marks what it cuts with an ellipsis
    return result.output


def test_suite_fits_80_columns_with_every_env_id_whole():
    lines = _at_80("suite", "table2").splitlines()
    for env_id in ("PendulumXi-v0", "InvertedDoublePendulumXi-v0", "HalfCheetahXi-v0"):
        assert any(f"│ {env_id} " in line for line in lines), env_id
    row = next(i for i, line in enumerate(lines) if "ReacherXi-v0" in line)
    assert "density.body1=2000, damping.joint1=2" in lines[row + 2]  # its harder row


def test_envs_says_what_a_variant_is_and_keeps_mappings_short():
    text = _at_80("envs", "HalfCheetahXi-Harder-v0")
    title = " ".join(text.split("┏")[0].split())
    assert title == ("HalfCheetahXi-Harder-v0 (HalfCheetahXi-v0 with gravity=-20, "
                     "damping.bthigh=12, damping.bshin=9, damping.bfoot=6)")
    assert "reproduces" not in text
    # Six parameters of its own and the eight every model has, a mapping's bodies in one line.
    assert len(text.splitlines()) <= 64
    wide = runner.invoke(app, ["envs", "HalfCheetahXi-Harder-v0"], env={"COLUMNS": "200"}).output
    rows = {line.split("│")[1].strip(): [c.strip() for c in line.split("│")[2:-1]]
            for line in wide.splitlines() if line.startswith("│")}
    # Seven body masses as their range and total; in "this env" only what the variant changes.
    assert rows["mass"] == ["total mass of the cheetah", "kg",
                            "0.884519 to 6.25021 (7 entries, total 14)", "="]
    assert rows["damping"][2:] == ["1.5 to 6 (6 entries, total 22.5)", "bthigh 12, bshin 9, bfoot 6"]
    assert rows["gravity"][2:] == ["-9.81", "-20"]
    assert "(reproduces HalfCheetah-v5 at default physics)" in _at_80("envs", "HalfCheetahXi-v0")
