#!/usr/bin/env bash
# Where a Fourier path sample spends its time (docs/benchmarks.md): perf (cpu-clock sampling,
# the only event a VM without PMU counters offers; callgrind cannot run hydra-fourier because
# libhwy's start-up uses rdtscp, which valgrind 3.19 rejects), one thread, per configuration:
#   before   HF_SIMD=sse2, fold_products=false   (the kernels and product count of the old code)
#   sse2     HF_SIMD=sse2, folded products
#   best     the best dispatch level, folded products (coefficient framebuffer)
#   best-rgb the best level, folded, per-sample zeroth colour (rgb framebuffer)
#   spec32, spectral (for comparison)
# Output: out/profile/<scene>/<config>.perf.txt (perf report) and a grouped table (stdout and
# out/profile/<scene>/summary.md).
#   scripts/profile_fourier.sh [SCENE=scenes/fourier/scene2_peaks.xml] [W=128] [SPP=32]
set -euo pipefail
cd "$(dirname "$0")/.."
SCENE=${1:-scenes/fourier/scene2_peaks.xml}; W=${2:-128}; SPP=${3:-32}
B=${HF_BUILD_DIR:-build}
OUT=out/profile/$(basename "$SCENE" .xml)
mkdir -p "$OUT"
run() {  # name env... -- args...
  local name=$1; shift
  local envs=()
  while [[ $1 != -- ]]; do envs+=("$1"); shift; done
  shift
  env "${envs[@]}" perf record -q -e cpu-clock -F 2000 -o "$OUT/$name.perf.data" -- \
    "$B/tools/hydra-fourier" -in "$SCENE" -width "$W" -height "$W" -spp "$SPP" --threads 1 --quiet \
    -out "$OUT/$name.exr" "$@" 2>/dev/null
  perf report -i "$OUT/$name.perf.data" --no-children --sort symbol --stdio 2>/dev/null > "$OUT/$name.perf.txt"
}
run before HF_SIMD=sse2 -- -integrator fourier -D fold_products=false
run sse2 HF_SIMD=sse2 -- -integrator fourier
run best HF_SIMD=auto -- -integrator fourier
run best-rgb HF_SIMD=auto -- -integrator fourier -D framebuffer=rgb
run spec32 HF_SIMD=auto -- -integrator spec32
run spectral HF_SIMD=auto -- -integrator spectral
/usr/bin/python3 scripts/profile_summary.py "$OUT" before sse2 best best-rgb spec32 spectral | tee "$OUT/summary.md"
