#!/usr/bin/env bash
# Create .venv and install the project with its tested working set.
# torch goes first, pinned, so that the requirements after it find it installed and pull no other
# build. From PyPI on Linux x86-64, torch is a CUDA build of several GB; TORCH_INDEX_URL
# (https://download.pytorch.org/whl/cpu) takes the CPU build instead. PYTHON picks the interpreter
# (3.11 or newer; default python3).
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
recent() { "$1" -c 'import sys; sys.exit(sys.version_info < (3, 11))'; }
if ! command -v "$PYTHON" >/dev/null; then
  echo "scripts/setup.sh: no Python interpreter '$PYTHON'; PYTHON=/path/to/python3.11 bash $0" >&2
  exit 1
fi
if ! recent "$PYTHON"; then
  echo "scripts/setup.sh: $PYTHON is $("$PYTHON" --version 2>&1); the working set (MuJoCo 4.0.1," \
       "Shimmy 2.1) needs Python 3.11 or newer: PYTHON=/path/to/python3.11 bash $0" >&2
  exit 1
fi
if [ -x .venv/bin/python ] && ! recent .venv/bin/python; then
  echo "scripts/setup.sh: .venv was made with $(.venv/bin/python --version 2>&1), older than 3.11;" \
       "remove it (rm -rf .venv) and run again" >&2
  exit 1
fi
"$PYTHON" -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q torch==2.13.0 ${TORCH_INDEX_URL:+--index-url "$TORCH_INDEX_URL"}
.venv/bin/python -m pip install -q -r requirements.txt
.venv/bin/python -m pip install -q -e .
