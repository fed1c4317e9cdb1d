#!/usr/bin/env bash
# The README's test command: set-up, build, then every GoogleTest executable and the repository check
# through ctest (docs/contributing.md, "Test tiers"). About 15 minutes on 2 cores from a fresh clone,
# the build included. .ci/run runs this first, then the Slurm test and the sanitizer suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd "${HF_BUILD_DIR:-build}"
ctest --output-on-failure -j"$(nproc)" --timeout 900
