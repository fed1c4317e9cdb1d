#!/usr/bin/env bash
# Setup + build + the whole test suite (what .ci/run calls), then, as root, the Slurm test, then the
# whole suite again under ASan + UBSan + LSan in its own build folder (scripts/test_sanitizers.sh,
# build-asan/; about 30 min on a 2-core machine, see docs/ROBUSTNESS.md).
#   HF_SKIP_SLURM=1        leave the Slurm test out
#   HF_SKIP_SANITIZERS=1   leave the sanitizer build and suite out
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
if [[ "${HF_SKIP_SANITIZERS:-}" == 1 ]]; then
  echo "test.sh: HF_SKIP_SANITIZERS=1: the sanitizer suite (scripts/test_sanitizers.sh) is left out"
else
  bash scripts/test_sanitizers.sh
fi
