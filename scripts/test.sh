#!/usr/bin/env bash
# Runs every check and test of hemopt. Sets up what is missing first.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh

# One build from a clean tree (what CI does): incremental compilation's caches
# would cost CPU time and about a GB of disk for nothing.
export CARGO_INCREMENTAL=0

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
# The libraries, binaries and test targets, then the documentation's examples;
# the examples/ programs (measurements, run by hand) are compiled by clippy
# above and not linked again here.
cargo test --workspace --lib --bins --tests
cargo test --workspace --doc
cargo test -p hemopt-core --features micromath --lib real::
echo "== the FMU under FMPy: hemopt fmu writes it, fmu/tests (pytest) run it"
scripts/setup-python.sh
# The hemopt that the tests above built, and the FMU's library in the same
# (test) profile; the FMU goes into a folder of its own. The Python package's
# crate is built with them, so that hemopt is compiled once with the features
# all three need (the package's build below reuses it, and rebuilds only PyO3,
# rust-numpy and the module, which maturin hands a PyO3 configuration file of
# its own); as an extension module, it does not link libpython.
PYO3_BUILD_EXTENSION_MODULE=1 PYO3_PYTHON="$PWD/target/python-venv/bin/python" \
  cargo build --profile test -p hemopt -p hemopt-fmu -p hemopt-python
rm -rf target/fmu-test
target/debug/hemopt fmu --out target/fmu-test/mount.fmu --library target/debug/libhemopt_fmu.so
PYTHONDONTWRITEBYTECODE=1 HEMOPT=target/debug/hemopt HEMOPT_FMU_LIBRARY=target/debug/libhemopt_fmu.so \
  HEMOPT_FMU=target/fmu-test/mount.fmu \
  target/python-venv/bin/python -m pytest -q -p no:cacheprovider fmu/tests
echo "== the Python package: pip install ./python (maturin), python/tests (pytest)"
# Built in the test profile's settings from what the line above built: cargo
# rustc's --profile test would make a test harness of the module, so maturin
# builds the dev profile at the test profile's opt-level (the test profile is
# the dev profile at opt-level 2, Cargo.toml; the two then share every
# artifact). --no-build-isolation: maturin from the pinned list.
PATH="$PWD/target/python-venv/bin:$PATH" CARGO_PROFILE_DEV_OPT_LEVEL=2 MATURIN_PEP517_ARGS="--profile dev" \
  target/python-venv/bin/python -m pip install --quiet --disable-pip-version-check --no-input \
  --no-build-isolation --no-deps --force-reinstall ./python
PYTHONDONTWRITEBYTECODE=1 HEMOPT=target/debug/hemopt \
  target/python-venv/bin/python -m pytest -q -p no:cacheprovider python/tests
# The type stubs against the module as built: every function, class and
# argument of hemopt._native in hemopt/_native.pyi, and the Python part typed.
# Run from target/, where its cache goes.
(cd target && python-venv/bin/python -m mypy.stubtest hemopt)
echo "== all checks and tests passed; the build folder holds $(du -sh target 2>/dev/null | cut -f1)"
