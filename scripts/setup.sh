#!/usr/bin/env bash
# Installs the Debian 12 packages hydra-fourier needs (idempotent; fast when already installed).
set -euo pipefail
PKGS=(cmake ninja-build g++ libembree-dev libtbb-dev libopenimageio-dev openimageio-tools
      libpugixml-dev libtinygltf-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
      python3 python3-numpy python3-matplotlib
      clang-14 libclang-rt-14-dev llvm-14)  # libFuzzer and llvm-cov for scripts/fuzz.sh
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
