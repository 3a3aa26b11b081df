#!/usr/bin/env bash
# Create .venv and install the project with its tested working set.
# torch goes first, pinned, so that the requirements after it find it installed and pull no other
# build. From PyPI on Linux x86-64, torch is a CUDA build of several GB; TORCH_INDEX_URL
# (https://download.pytorch.org/whl/cpu) takes the CPU build instead.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q torch==2.13.0 ${TORCH_INDEX_URL:+--index-url "$TORCH_INDEX_URL"}
.venv/bin/python -m pip install -q -r requirements.txt
.venv/bin/python -m pip install -q -e .
