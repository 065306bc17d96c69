#!/usr/bin/env bash
# The main job: the paper's studies on the built-in defaults into hemopt-out/.
# Extra arguments go to `hemopt reproduce` (e.g. --quick, --seed N, --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --no-qemu
cargo run --release -p hemopt -- reproduce "$@"
