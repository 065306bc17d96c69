#!/usr/bin/env bash
# Runs every check and test of hemopt. Sets up what is missing first.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh

echo "== format"
cargo fmt --all -- --check
echo "== clippy (warnings are errors)"
cargo clippy --workspace --all-targets -- -D warnings
echo "== core for the Cortex-M4F (thumbv7em-none-eabihf), with and without defmt"
cargo build -p hemopt-core --target thumbv7em-none-eabihf
cargo build -p hemopt-core --target thumbv7em-none-eabihf --features defmt
cargo build -p hemopt-core --target thumbv7em-none-eabihf --features micromath
echo "== tests"
cargo test --workspace
cargo test -p hemopt-core --features micromath --lib real::
