"""`python -m mvc_cli`: the `mvc` command line."""

from mvc_cli import app

app()
