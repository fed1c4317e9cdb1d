#!/usr/bin/env bash
# Setup + build + the whole test suite (what .ci/run calls), then, as root, the Slurm test; with
# HF_SANITIZERS=1 also the whole suite again under ASan + UBSan + LSan in its own build folder
# (scripts/test_sanitizers.sh, build-asan/; about 33 min more on a 2-core machine, docs/ROBUSTNESS.md).
#   HF_SKIP_SLURM=1        leave the Slurm test out
#   HF_SANITIZERS=1        add the sanitizer build and suite (not yet in CI: see docs/ROBUSTNESS.md)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd "${HF_BUILD_DIR:-build}"
ctest --output-on-failure -j"$(nproc)" --timeout 900
cd - >/dev/null
# A split render on a real Slurm (installed here, single node on localhost; about a minute):
# scripts/slurm/test_local_cluster.sh. Needs root; HF_SKIP_SLURM=1 leaves it out.
if [[ "${HF_SKIP_SLURM:-}" == 1 ]]; then
  echo "test.sh: HF_SKIP_SLURM=1: the Slurm test is left out"
elif [[ $(id -u) != 0 ]]; then
  echo "test.sh: not root: the Slurm test (scripts/slurm/test_local_cluster.sh) is left out"
else
  bash scripts/slurm/test_local_cluster.sh "${HF_BUILD_DIR:-build}/tools/hydra-fourier"
fi
# The sanitizer build of the whole suite (its own build folder, never ./build).
if [[ "${HF_SANITIZERS:-}" != 1 ]]; then
  echo "test.sh: the sanitizer suite is a separate command: bash scripts/test_sanitizers.sh (or HF_SANITIZERS=1)"
else
  bash scripts/test_sanitizers.sh
fi
