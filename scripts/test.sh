#!/usr/bin/env bash
# Runs every check and test of hemopt. Sets up what is missing first.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh

msrv="$(sed -n 's/^rust-version *= *"\([0-9.]*\)".*/\1/p' Cargo.toml | head -n 1)"

echo "== format"
cargo fmt --all -- --check
echo "== clippy (warnings are errors)"
cargo clippy --workspace --all-targets -- -D warnings
echo "== clippy on the firmware for the Cortex-M4F (thumbv7em-none-eabihf)"
cargo clippy -p hemopt-firmware-sim --target thumbv7em-none-eabihf -- -D warnings
echo "== documentation (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p hemopt-firmware-sim --target thumbv7em-none-eabihf
echo "== core for the Cortex-M4F (thumbv7em-none-eabihf), with and without defmt"
cargo build -p hemopt-core --target thumbv7em-none-eabihf
cargo build -p hemopt-core --target thumbv7em-none-eabihf --features defmt
cargo build -p hemopt-core --target thumbv7em-none-eabihf --features micromath
echo "== core for the Cortex-M0+ (thumbv6m-none-eabi) and RISC-V (riscv32imac-unknown-none-elf)"
for t in thumbv6m-none-eabi riscv32imac-unknown-none-elf; do
  cargo build -p hemopt-core --target "$t"
  cargo build -p hemopt-core --target "$t" --features micromath
done
echo "== rust-version $msrv: the workspace and the firmware build with it"
CARGO_TARGET_DIR=target/msrv cargo "+$msrv" check --workspace --all-targets
CARGO_TARGET_DIR=target/msrv cargo "+$msrv" check -p hemopt-core -p hemopt-firmware-sim --target thumbv7em-none-eabihf
echo "== tests"
cargo test --workspace
cargo test -p hemopt-core --features micromath --lib real::
