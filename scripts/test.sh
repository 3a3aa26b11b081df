#!/usr/bin/env bash
# Set up .venv, then lint (ruff) and run the test suite, on every core (pytest-xdist's -n auto:
# about 3.5 minutes on 2 cores; `.venv/bin/python -m pytest tests/test_x.py` runs one file).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/ruff check .
exec .venv/bin/python -m pytest -n auto "$@"
