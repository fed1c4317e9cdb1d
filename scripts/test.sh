#!/usr/bin/env bash
# Setup + build + the whole test suite (what .ci/run calls).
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
