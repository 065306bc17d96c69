#!/usr/bin/env bash
# Installs what hemopt's builds and tests need on a fresh machine: the Rust
# toolchain of rust-toolchain.toml (the declared rust-version) with clippy,
# rustfmt and the microcontroller targets (Cortex-M4F for the firmware,
# Cortex-M0+ and RISC-V for the core), and QEMU. Safe to run again: it only
# installs what is missing. `--no-qemu` skips QEMU (what `reproduce` needs).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v rustup >/dev/null 2>&1; then
  echo "setup: rustup is missing: install a Rust toolchain (rustup) first" >&2
  exit 1
fi

channel="$(sed -n 's/^channel *= *"\(.*\)".*/\1/p' rust-toolchain.toml | head -n 1)"
TARGETS="thumbv7em-none-eabihf thumbv6m-none-eabi riscv32imac-unknown-none-elf"
if ! rustup run "$channel" rustc --version >/dev/null 2>&1; then
  echo "setup: installing Rust $channel (rust-toolchain.toml)"
  rustup toolchain install "$channel" --profile minimal --component clippy,rustfmt
fi
installed="$(rustup component list --installed --toolchain "$channel" 2>/dev/null || true)"
for c in clippy rustfmt; do
  if ! grep -q "^$c" <<<"$installed"; then
    rustup component add --toolchain "$channel" "$c"
  fi
done
installed="$(rustup target list --installed --toolchain "$channel" 2>/dev/null || true)"
for t in $TARGETS; do
  if ! grep -qx "$t" <<<"$installed"; then
    echo "setup: adding Rust target $t"
    rustup target add --toolchain "$channel" "$t"
  fi
done

if [ "${1:-}" != "--no-qemu" ] && ! command -v qemu-system-arm >/dev/null 2>&1; then
  echo "setup: installing qemu-system-arm"
  if [ "$(id -u)" = "0" ]; then SUDO=""; else SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends qemu-system-arm
fi
