#!/usr/bin/env bash
# Installs what hemopt's checks and tests (scripts/test.sh) need on a fresh
# machine: the toolchain of the main job (scripts/setup-toolchain.sh), then
# clippy, rustfmt, the microcontroller targets (Cortex-M4F for the firmware,
# Cortex-M0+ and RISC-V for the core) and QEMU for the firmware tests. Safe to
# run again: it only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup-toolchain.sh

channel="$(sed -n 's/^channel *= *"\(.*\)".*/\1/p' rust-toolchain.toml | head -n 1)"
installed="$(rustup component list --installed --toolchain "$channel" 2>/dev/null || true)"
for c in clippy rustfmt; do
  if ! grep -q "^$c" <<<"$installed"; then
    echo "setup: adding Rust component $c"
    rustup component add --toolchain "$channel" "$c"
  fi
done
TARGETS="thumbv7em-none-eabihf thumbv6m-none-eabi riscv32imac-unknown-none-elf"
installed="$(rustup target list --installed --toolchain "$channel" 2>/dev/null || true)"
for t in $TARGETS; do
  if ! grep -qx "$t" <<<"$installed"; then
    echo "setup: adding Rust target $t"
    rustup target add --toolchain "$channel" "$t"
  fi
done

if ! command -v qemu-system-arm >/dev/null 2>&1; then
  echo "setup: installing qemu-system-arm"
  if [ "$(id -u)" = "0" ]; then SUDO=""; else SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends qemu-system-arm
fi
