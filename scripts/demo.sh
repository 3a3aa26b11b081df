#!/usr/bin/env bash
# The main job on a fresh machine: set up .venv, then a short transfer demo (train MVC on
# PendulumXi-v0, fine-tune on PendulumXi-Harder-v0, print zero-shot vs fine-tuned returns).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
exec .venv/bin/mvc demo "$@"
