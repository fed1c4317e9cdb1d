#!/usr/bin/env bash
# The speed targets of the Fourier transport (docs/benchmarks.md, "Fourier transport speed"): wall time of
# spectral, spec32 and fourier (automatic M; coefficient and rgb framebuffers; folded and unfolded
# products) on the peaked-lamp scenes at 128x128 and 256x256, 64 spp, at the baseline (SSE2) and the
# best dispatch level, repetitions interleaved; then the kernel micro-benchmarks per level.
# Run on an otherwise idle machine after scripts/build.sh (docs/benchmarks.md).
#   scripts/bench_fourier_speed.sh [OUT=out/speed] [REPEATS=5] [SIZES="128 256"]
# Environment: SCENES="scene2_peaks" (a subset of the two scenes, e.g. to split the run into
# shorter chunks), KERNELS=0 (skip the kernel micro-benchmarks).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/speed}; R=${2:-5}; SIZES=${3:-128 256}
B=${HF_BUILD_DIR:-build}
mkdir -p "$OUT"
for s in ${SCENES:-scene2_peaks scene3_fl10_rgb_led}; do
  for w in $SIZES; do
    for lvl in sse2 auto; do
      echo "== $s ${w}x${w} 64 spp HF_SIMD=$lvl"
      HF_SIMD=$lvl "$B/bench/bench_scenes" --scene scenes/fourier/$s.xml --experiments speed --repeats "$R" \
        --width "$w" --height "$w" --spp 64 --out "$OUT/${s}_${w}_$lvl" 2>&1 | grep -v '^texture'
    done
  done
done
[[ ${KERNELS:-1} == 0 ]] && exit 0
echo "== kernels per dispatch level (ns per call)"
"$B/bench/bench_fourier" --benchmark_filter='Level|LinearColor' --benchmark_repetitions=3 --benchmark_min_time=0.1 \
  --benchmark_report_aggregates_only=true --benchmark_out="$OUT/kernels.json" --benchmark_out_format=json |
  tee "$OUT/kernels.txt"
