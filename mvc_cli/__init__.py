"""The `mvc` command line: thin Typer commands over `mvc_envs`, `mvc_agent` and `mvc_bench`.

Each command parses and validates its input, calls library code, and prints with rich.
A user mistake ends in one red line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

from mvc_cli import agent, bench, envs, sweep, toy  # noqa: F401 - each module registers its commands
from mvc_cli.common import app

__all__ = ["app"]
