#!/usr/bin/env bash
# Creates the virtual environment of hemopt's Python tests at
# target/python-venv and installs scripts/python-requirements.txt (pinned)
# into it. Safe to run again: it only does what is missing (the environment
# when there is none; the packages when the list changed since the last
# install, which it records in target/python-venv/.requirements.sha256).
# PYTHON names the interpreter to build it from (default: python3, 3.10 or
# newer). Prints nothing when there is nothing to do.
set -euo pipefail
cd "$(dirname "$0")/.."

venv=target/python-venv
req=scripts/python-requirements.txt
python="${PYTHON:-python3}"

if [ ! -x "$venv/bin/python" ]; then
  echo "setup-python: creating $venv with $("$python" --version 2>&1)"
  if ! "$python" -m venv "$venv"; then
    echo "setup-python: '$python -m venv' failed: install Python 3.10+ with its venv module (Debian: apt-get install python3-venv)" >&2
    exit 1
  fi
fi
want="$(sha256sum "$req" | cut -d' ' -f1) $("$venv/bin/python" --version 2>&1)"
stamp="$venv/.requirements.sha256"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "$want" ]; then
  echo "setup-python: installing $req into $venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-input -r "$req"
  printf '%s\n' "$want" >"$stamp"
fi
