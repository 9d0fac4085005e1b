#!/usr/bin/env bash
# Everything CI runs, from a fresh machine: system packages for headless rendering and the
# window test, formatting, lints, every test, then the app itself under Xvfb.
# Usage: ./scripts/test.sh   (from anywhere inside the repository)
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo >/dev/null 2>&1; then
  echo "error: cargo is not installed; install Rust 1.95 or newer from https://rustup.rs" >&2
  exit 1
fi

# Lavapipe (Vulkan on the CPU) renders the image snapshots; Xvfb and friends run the real
# window in scripts/gui-smoke.sh.
need="mesa-vulkan-drivers libvulkan1 xvfb xdotool x11-apps x11-utils imagemagick"
if ! dpkg -s $need >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo=sudo
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q
  $sudo apt-get install -y -q $need
fi
# One rasteriser for every snapshot, made and compared alike.
export WGPU_BACKEND=vulkan

cargo fmt --all -- --check
cargo clippy --all-targets --locked -- -D warnings
cargo test --locked
# The headless command-line tool builds on its own, without egui, winit or wgpu.
cargo build --locked --no-default-features --features cli --bin diaco
cargo build --locked --bins --example pointer_probe
./scripts/gui-smoke.sh target/debug/diaco target/gui-smoke.png
