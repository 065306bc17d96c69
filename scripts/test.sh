#!/usr/bin/env bash
# Runs every check and test of hemopt. Sets up what is missing first.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh

echo "== rust-version: the toolchain is the declared one"
msrv="$(sed -n 's/^rust-version *= *"\([0-9.]*\)".*/\1/p' Cargo.toml | head -n 1)"
channel="$(sed -n 's/^channel *= *"\(.*\)".*/\1/p' rust-toolchain.toml | head -n 1)"
if [ "$msrv" != "$channel" ]; then
  echo "rust-version $msrv (Cargo.toml) differs from the toolchain $channel (rust-toolchain.toml)" >&2
  exit 1
fi
rustc --version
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
echo "== tests"
cargo test --workspace
cargo test -p hemopt-core --features micromath --lib real::
echo "== the FMU under FMPy: hemopt fmu writes it, fmu/tests (pytest) run it"
scripts/setup-python.sh
# The hemopt that the tests above built, and the FMU's library in the same
# (test) profile; the FMU goes into a folder of its own.
cargo build --profile test -p hemopt -p hemopt-fmu
rm -rf target/fmu-test
target/debug/hemopt fmu --out target/fmu-test/mount.fmu --library target/debug/libhemopt_fmu.so
PYTHONDONTWRITEBYTECODE=1 HEMOPT=target/debug/hemopt HEMOPT_FMU_LIBRARY=target/debug/libhemopt_fmu.so \
  HEMOPT_FMU=target/fmu-test/mount.fmu \
  target/python-venv/bin/python -m pytest -q -p no:cacheprovider fmu/tests
