#!/usr/bin/env bash
# Setup + build + the whole test suite (what .ci/run calls).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd "${HF_BUILD_DIR:-build}"
ctest --output-on-failure -j"$(nproc)" --timeout 900
