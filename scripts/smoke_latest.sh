#!/usr/bin/env bash
# The declared ranges, not the pinned set: a fresh venv gets the newest release pyproject.toml
# allows of every dependency but torch (2.13.0, the CPU build on this machine), the package is installed
# from a built wheel (not editable), and the smoke tests run against that install from outside
# the checkout: every env family makes and steps, `mvc train` runs, a tiny `mvc bench` runs.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
PYTHON=${PYTHON:-python3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "smoke_latest: a fresh venv in $work" >&2
"$PYTHON" -m venv "$work/venv"
pip=("$work/venv/bin/python" -m pip --disable-pip-version-check)
"${pip[@]}" install --progress-bar off --upgrade pip >/dev/null
"${pip[@]}" install --progress-bar off torch==2.13.0 ${TORCH_INDEX_URL:+--index-url "$TORCH_INDEX_URL"}
# torch stays the build installed above (a newer one would be a CUDA build of several GB here).
echo "torch==2.13.0" > "$work/constraints.txt"
"${pip[@]}" install --progress-bar off --upgrade --upgrade-strategy eager -c "$work/constraints.txt" \
  "$repo[test,tensorboard]"
"${pip[@]}" list --format=freeze | grep -i -E '^(mujoco|dm.control|gymnasium|stable.baselines3|shimmy|numpy|torch)=' >&2
cp -r "$repo/tests" "$work/tests"
cd "$work"  # the checkout is not on the path: what runs is the installed package
"$work/venv/bin/python" -c 'import mvc_envs, sys; sys.exit("mvc_envs imported from the checkout" if "'"$repo"'" in mvc_envs.__file__ else 0)'
exec "$work/venv/bin/python" -m pytest -q -p no:cacheprovider -m smoke tests/test_smoke.py
