#!/usr/bin/env bash
# Create .venv and install the project with its tested working set.
# torch goes first, explicitly: a bare `torch` requirement would pull a multi-GB CUDA build.
# TORCH_INDEX_URL (e.g. https://download.pytorch.org/whl/cpu) picks the index it comes from.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q torch==2.13.0 ${TORCH_INDEX_URL:+--index-url "$TORCH_INDEX_URL"}
.venv/bin/python -m pip install -q -r requirements.txt
.venv/bin/python -m pip install -q -e .
