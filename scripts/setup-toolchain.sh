#!/usr/bin/env bash
# Installs what the main job (scripts/reproduce.sh) needs on a fresh machine: the
# host Rust toolchain of rust-toolchain.toml (the declared rust-version), minimal
# profile, and nothing else — no lints, no microcontroller targets, no QEMU
# (scripts/setup.sh adds those for the tests). Safe to run again: it only
# installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v rustup >/dev/null 2>&1; then
  echo "setup: rustup is missing: install a Rust toolchain (rustup) first" >&2
  exit 1
fi

channel="$(sed -n 's/^channel *= *"\(.*\)".*/\1/p' rust-toolchain.toml | head -n 1)"
if ! rustup run "$channel" rustc --version >/dev/null 2>&1; then
  echo "setup: installing Rust $channel (rust-toolchain.toml)"
  rustup toolchain install "$channel" --profile minimal
fi
