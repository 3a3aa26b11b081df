#!/usr/bin/env bash
# Create .venv and install the project with its tested working set, saying what it does as it
# goes. torch goes first, pinned, so that the requirements after it find it installed and pull no
# other build. From PyPI on Linux x86-64, torch is a CUDA build of several GB; TORCH_INDEX_URL
# (https://download.pytorch.org/whl/cpu) takes the CPU build instead. PYTHON picks the interpreter
# (3.11 or newer; default python3). A .venv already set up from these same files is kept as it is
# (.venv/.setup-stamp records them); FORCE=1 installs again.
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
stamp=$(cat requirements.txt pyproject.toml scripts/setup.sh | "$PYTHON" -c \
  'import hashlib, sys; print(hashlib.sha256(sys.stdin.buffer.read()).hexdigest())')
if [ "${FORCE:-0}" != 1 ] && [ -x .venv/bin/mvc ] && [ "$(cat .venv/.setup-stamp 2>/dev/null)" = "$stamp" ]; then
  echo "setup: .venv is up to date (FORCE=1 bash $0 installs again)" >&2
  exit 0
fi
step() { echo "setup: $*" >&2; }
pip=(.venv/bin/python -m pip --disable-pip-version-check)
step "creating .venv with $("$PYTHON" --version 2>&1)"
"$PYTHON" -m venv .venv
step "upgrading pip"
"${pip[@]}" install -q --progress-bar off --upgrade pip
step "installing torch 2.13.0 (CPU wheel where one is on disk)"
"${pip[@]}" install --progress-bar off torch==2.13.0 ${TORCH_INDEX_URL:+--index-url "$TORCH_INDEX_URL"}
step "installing the working set (requirements.txt: about a minute)"
"${pip[@]}" install --progress-bar off -r requirements.txt
step "installing the project (editable)"
"${pip[@]}" install -q --progress-bar off -e .
echo "$stamp" > .venv/.setup-stamp
step "done: .venv/bin/mvc --help"
