#!/usr/bin/env bash
# The main job: the paper's studies on the built-in defaults into
# hemopt-out/reproduce/ (each command has its own folder under hemopt-out/).
# Extra arguments go to `hemopt reproduce` (e.g. --quick, --seed N, --out DIR).
# Sets up the host toolchain only (scripts/setup-toolchain.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-toolchain.sh
cargo run --release -p hemopt -- reproduce "$@"
