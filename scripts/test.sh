#!/usr/bin/env bash
# Setup + build + the whole test suite (what .ci/run calls), then, as root, the Slurm test, then the
# whole suite again under ASan + UBSan + LSan in its own build folder (scripts/test_sanitizers.sh,
# build-asan/; about 37 min more on a 2-core machine from a clean clone, docs/ROBUSTNESS.md).
#   HF_SKIP_SLURM=1        leave the Slurm test out
#   HF_SKIP_SANITIZERS=1   leave the sanitizer build and suite out (HF_SANITIZERS=0 does the same)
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
if [[ "${HF_SKIP_SANITIZERS:-}" == 1 || "${HF_SANITIZERS:-}" == 0 ]]; then
  echo "test.sh: HF_SKIP_SANITIZERS=1 (or HF_SANITIZERS=0): the sanitizer suite is left out (bash scripts/test_sanitizers.sh runs it)"
else
  bash scripts/test_sanitizers.sh
fi
