"""Where things live: the import direction between the packages, and one place for run settings."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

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


def _intra_package_imports(package: Path) -> dict[str, set[str]]:
    """``{module: modules of the same package it imports}`` of the flat package ``package``, from
    every ``import`` and ``from ... import`` statement in it, at any depth (function-level ones
    too). ``from pkg import name`` counts as importing the submodule ``name`` where there is one,
    else as importing ``pkg/__init__.py`` (written ``__init__``)."""
    name = package.name
    modules = {path.stem for path in package.glob("*.py")}
    graph: dict[str, set[str]] = {}
    for path in sorted(package.glob("*.py")):
        found: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    parts = alias.name.split(".")
                    if parts[0] == name:
                        found.add(parts[1] if len(parts) > 1 else "__init__")
            elif isinstance(node, ast.ImportFrom):
                if node.level > 1:
                    continue  # above the package
                parts = [] if node.module is None else node.module.split(".")
                if node.level == 0:
                    if parts[0] != name:
                        continue
                    parts = parts[1:]
                if parts:
                    found.add(parts[0])
                else:  # from pkg import a, b (or from . import a, b)
                    found |= {a.name if a.name in modules else "__init__" for a in node.names}
        graph[path.stem] = found & modules - {path.stem}
    return graph


def _a_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import circle of ``graph`` (``[a, b, ..., a]``), or None if it is a DAG."""
    state: dict[str, str] = {}  # "open" while on the current path, "done" once explored

    def visit(node: str, path: list[str]) -> list[str] | None:
        state[node] = "open"
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                return [*path[path.index(nxt):], node, nxt] if nxt in path else [node, nxt]
            if nxt not in state and (cycle := visit(nxt, [*path, node])):
                return cycle
        state[node] = "done"
        return None

    for start in sorted(graph):
        if start not in state and (cycle := visit(start, [])):
            return cycle
    return None


def test_the_bench_modules_import_each_other_without_a_circle(tmp_path):
    graph = _intra_package_imports(Path(__file__).parents[1] / "mvc_bench")
    assert "protocol" in graph and graph["protocol"], graph  # the parse found the package's imports
    cycle = _a_cycle(graph)
    assert cycle is None, f"mvc_bench imports in a circle: {' -> '.join(cycle)}"
    # The check itself sees a circle closed by an import inside a function, and `from pkg import`.
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from pkg.b import f\n")
    (pkg / "b.py").write_text("def f():\n    from pkg import c\n")
    (pkg / "c.py").write_text("import os\nfrom . import a\n")
    found = _intra_package_imports(pkg)
    assert found == {"__init__": set(), "a": {"b"}, "b": {"c"}, "c": {"a"}}
    assert _a_cycle(found) == ["a", "b", "c", "a"]
    (pkg / "c.py").write_text("import os\n")
    assert _a_cycle(_intra_package_imports(pkg)) is None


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
    # The README's command (the suite but its slow tests), the slow tests, the newest releases,
    # the docs site.
    assert ci[-4:] == ["bash scripts/test.sh", "bash scripts/test.sh -m slow",
                       "bash scripts/smoke_latest.sh", "bash scripts/docs.sh"]
    assert "bash scripts/test.sh" in (root / "README.md").read_text()
    steps = [line for line in (root / "scripts" / "test.sh").read_text().splitlines()
             if line.startswith((".venv/", "exec ", "bash "))]
    assert steps == ["bash scripts/setup.sh", ".venv/bin/ruff check .",
                     'exec .venv/bin/python -m pytest -n auto -m "not slow and not docs" "$@"']
