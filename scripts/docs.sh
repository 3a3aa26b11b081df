#!/usr/bin/env bash
# Build the docs site into site/ and check it in a real browser.
#  1. scripts/setup.sh (the project's .venv), then MkDocs Material (requirements-docs.txt).
#  2. Debian's chromium and Mesa's EGL (for MuJoCo's off-screen pictures), from apt where they
#     are missing (as root; else it says what to install).
#  3. The generated pages: docs/envs/ (scripts/env_pages.py: a page per env family, with two
#     pictures each) and docs/cli.md (Typer's own Markdown of the `mvc` CLI).
#  4. mkdocs build --strict (warnings are errors: a link to a missing page or anchor fails).
#  5. tests/test_docs_site.py: every page opened in headless Chromium; env pages show their
#     pictures; no link is broken.
# Open site/index.html in a browser, or serve it: .venv/bin/mkdocs serve.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
echo "docs: installing MkDocs Material (requirements-docs.txt)" >&2
.venv/bin/python -m pip install -q --disable-pip-version-check --progress-bar off -r requirements-docs.txt
missing=()
command -v chromium >/dev/null || missing+=(chromium)
ldconfig -p | grep -q 'libEGL_mesa.so' || missing+=(libegl1 libegl-mesa0 libgl1-mesa-dri)
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "docs: installing ${missing[*]} (apt)" >&2
    apt-get install -y -q "${missing[@]}" >/dev/null || { apt-get update -q >/dev/null && apt-get install -y -q "${missing[@]}" >/dev/null; }
  else
    echo "scripts/docs.sh: needs ${missing[*]}: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi
export MUJOCO_GL=${MUJOCO_GL:-egl} NO_MKDOCS_2_WARNING=1
echo "docs: generating the env pages and their pictures (about a minute)" >&2
rm -rf docs/envs
.venv/bin/python scripts/env_pages.py docs/envs
.venv/bin/typer mvc_cli utils docs --name mvc --title "CLI reference" --output docs/cli.md
echo "docs: building site/ (mkdocs build --strict)" >&2
.venv/bin/mkdocs build --strict --quiet
echo "docs: checking site/ in headless Chromium" >&2
.venv/bin/python -m pytest -p no:xdist -p no:cacheprovider -m docs tests/test_docs_site.py "$@"
