#!/usr/bin/env bash
# Installs what hemopt's builds and tests need on a fresh machine: the Cortex-M4F
# Rust target and QEMU. Safe to run again: it only installs what is missing.
set -euo pipefail

if ! command -v cargo >/dev/null 2>&1; then
  echo "setup: cargo is missing: install a Rust toolchain (rustup) first" >&2
  exit 1
fi

if ! rustup target list --installed 2>/dev/null | grep -qx thumbv7em-none-eabihf; then
  echo "setup: adding Rust target thumbv7em-none-eabihf"
  rustup target add thumbv7em-none-eabihf
fi

if [ "${1:-}" != "--no-qemu" ] && ! command -v qemu-system-arm >/dev/null 2>&1; then
  echo "setup: installing qemu-system-arm"
  if [ "$(id -u)" = "0" ]; then SUDO=""; else SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends qemu-system-arm
fi
