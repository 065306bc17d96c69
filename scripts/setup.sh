#!/usr/bin/env bash
# Installs what hemopt's builds and tests need on a fresh machine: the
# microcontroller Rust targets (Cortex-M4F for the firmware, Cortex-M0+ and
# RISC-V for the core), the toolchain of the declared rust-version (checked by
# scripts/test.sh) and QEMU. Safe to run again: it only installs what is missing.
# `--no-qemu` skips QEMU and the rust-version toolchain (what `reproduce` needs).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo >/dev/null 2>&1; then
  echo "setup: cargo is missing: install a Rust toolchain (rustup) first" >&2
  exit 1
fi

TARGETS="thumbv7em-none-eabihf thumbv6m-none-eabi riscv32imac-unknown-none-elf"
installed="$(rustup target list --installed 2>/dev/null || true)"
for t in $TARGETS; do
  if ! grep -qx "$t" <<<"$installed"; then
    echo "setup: adding Rust target $t"
    rustup target add "$t"
  fi
done

if [ "${1:-}" != "--no-qemu" ]; then
  # The oldest Rust the workspace declares (root Cargo.toml), with the firmware
  # target, for the rust-version check.
  msrv="$(sed -n 's/^rust-version *= *"\([0-9.]*\)".*/\1/p' Cargo.toml | head -n 1)"
  if [ -n "$msrv" ]; then
    if ! rustup run "$msrv" rustc --version >/dev/null 2>&1; then
      echo "setup: installing Rust $msrv (the declared rust-version)"
      rustup toolchain install "$msrv" --profile minimal
    fi
    if ! rustup target list --installed --toolchain "$msrv" 2>/dev/null | grep -qx thumbv7em-none-eabihf; then
      rustup target add --toolchain "$msrv" thumbv7em-none-eabihf
    fi
  fi
  if ! command -v qemu-system-arm >/dev/null 2>&1; then
    echo "setup: installing qemu-system-arm"
    if [ "$(id -u)" = "0" ]; then SUDO=""; else SUDO="sudo"; fi
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq --no-install-recommends qemu-system-arm
  fi
fi
