#!/usr/bin/env bash
# Configures (once) and builds hydra-fourier with Ninja into ./build (or $HF_BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${HF_BUILD_DIR:-build}
if [ ! -f "$B/build.ninja" ]; then
  cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$B" "$@"
