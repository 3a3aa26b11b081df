"""Where things live: the import direction between the packages, and one place for run settings."""

from __future__ import annotations

import subprocess
import sys

import pytest
import torch


def _imported_after(statement: str) -> set[str]:
    """The top-level modules a fresh interpreter holds after running ``statement``."""
    code = f"import sys\n{statement}\nprint(' '.join(sorted({{m.split('.')[0] for m in sys.modules}})))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(result.stdout.split())


def test_importing_the_bench_loads_neither_the_mvc_agent_nor_torch():
    modules = _imported_after("import mvc_bench, mvc_bench.report, mvc_bench.store, mvc_bench.toy")
    assert "mvc_bench" in modules
    assert "mvc_agent" not in modules and "torch" not in modules


def test_the_envs_stand_alone():
    modules = _imported_after("import mvc_envs")
    assert "mvc_agent" not in modules and "torch" not in modules and "mvc_bench" not in modules


def test_an_mvc_spec_is_what_loads_the_agent():
    modules = _imported_after("from mvc_bench import parse_agent_spec; parse_agent_spec('sb3:TD3')")
    assert "mvc_agent" not in modules
    modules = _imported_after("from mvc_bench import parse_agent_spec; parse_agent_spec('mvc')")
    assert "mvc_agent" in modules


def test_the_agent_never_imports_the_bench():
    modules = _imported_after("import mvc_agent, mvc_agent.loop, mvc_agent.checkpoint")
    assert "mvc_bench" not in modules


def test_run_settings_set_threads_and_flush_denormals():
    from mvc_bench.runtime import apply_run_settings

    before = torch.get_num_threads()
    try:
        assert apply_run_settings(2) == {"threads": 2, "flush_denormal": True}
        assert torch.get_num_threads() == 2
        assert torch.tensor([1e-40], dtype=torch.float32).mul(1.0).item() == 0.0
    finally:
        torch.set_num_threads(before)
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="threads must be a positive integer"):
            apply_run_settings(bad)


def test_a_records_cpu_is_its_model_name_and_the_instruction_sets_that_decide_its_rounding(tmp_path):
    from mvc_bench.runtime import cpu

    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 7B13\n"
                    "flags\t\t: fpu sse2 avx2 fma avx512f\n\nprocessor\t: 1\n"
                    "model name\t: other\nflags\t\t: amx_bf16\n")
    assert cpu(str(info)) == {"model": "AMD EPYC 7B13", "isa": ["avx2", "fma", "avx512f"]}
    info.write_text("processor\t: 0\n")
    assert cpu(str(info)) == {"model": "unknown", "isa": []}
    assert cpu(str(tmp_path / "absent"))["isa"] is None


def test_ci_runs_the_readmes_test_command_which_lints_before_the_tests():
    from pathlib import Path

    root = Path(__file__).parents[1]
    ci = [line for line in (root / ".ci" / "run").read_text().splitlines()
          if line and not line.startswith("#")]
    assert ci[-1] == "bash scripts/test.sh"
    assert "bash scripts/test.sh" in (root / "README.md").read_text()
    steps = [line for line in (root / "scripts" / "test.sh").read_text().splitlines()
             if line.startswith((".venv/", "exec ", "bash "))]
    assert steps == ["bash scripts/setup.sh", ".venv/bin/ruff check .",
                     'exec .venv/bin/python -m pytest "$@"']
