"""The `mvc` command line: thin Typer commands over `mvc_envs` and `mvc_agent`.

Each command parses and validates its input, calls library code, and prints with rich.
A user mistake ends in one red line on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

from typing import NoReturn

import typer
from rich.console import Console

app = typer.Typer(
    name="mvc",
    help="Perturbable-physics environments and the MVC agent: train, transfer, evaluate, benchmark.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
console = Console()
err_console = Console(stderr=True)


def fail(message: str) -> NoReturn:
    """Print one clear error line to stderr and exit with code 2 (a user mistake)."""
    err_console.print(f"[bold red]error:[/] {message}", highlight=False)
    raise typer.Exit(code=2)


# --- environments -----------------------------------------------------------------------------


# --- agent: train / transfer / eval / demo ------------------------------------------------------


# --- benchmark: bench / plot / report -----------------------------------------------------------


# --- the illustrative MDP ----------------------------------------------------------------------


if __name__ == "__main__":
    app()
