#!/usr/bin/env bash
# Set up .venv, then lint (ruff) and run the test suite, on every core (pytest-xdist's -n auto:
# about 4 minutes on 2 cores), but the tests marked slow (each over ~10 s: kill -9 faults, the Ray
# backend) and the docs site's (marked docs: scripts/docs.sh builds the site and runs them);
# `bash scripts/test.sh -m slow` runs the slow ones (CI runs all three; the last -m wins), and
# `.venv/bin/python -m pytest tests/test_x.py` runs one file.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/ruff check .
exec .venv/bin/python -m pytest -n auto -m "not slow and not docs" "$@"
