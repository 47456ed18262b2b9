#!/usr/bin/env bash
# Creates the project's virtual environment (default .venv, or $VENV) and installs newton-stairs with its
# pinned dependencies (constraints.txt) and the dev tools. Safe to re-run.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${VENV:-.venv}
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q --disable-pip-version-check -c constraints.txt -e '.[dev]' 2>&1 \
  | grep -v "^WARNING: Location '.*' is ignored" || true
"$venv/bin/python" -c "import newton_stairs.kernels, newton, warp, torch, rsl_rl, tyro, pxr" \
  || { echo "setup failed: the environment in $venv cannot import the project's dependencies" >&2; exit 1; }
