#!/usr/bin/env bash
# The renderer-core, kernel and accuracy benchmarks of docs/benchmarks.md. Run on an otherwise idle machine after
# scripts/build.sh. Results go to out/bench/ (tables printed, CSV/JSON/PNG written).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${HF_BUILD_DIR:-build}
OUT=${1:-out/bench}
mkdir -p "$OUT"
echo "== renderer core: default Cornell box, 256x256, 64 spp, all cores"
"$B/bench/bench_render" --width 256 --height 256 --spp 64 --json "$OUT/render.json" | tee "$OUT/render.txt"
echo "== hydra_fourier micro-benchmarks"
"$B/bench/bench_fourier" --benchmark_out="$OUT/fourier.json" --benchmark_out_format=json | tee "$OUT/fourier.txt"
echo "== Fourier integrators vs Spec32/Spec4"
bash scripts/measure_fourier.sh "$OUT/fourier_scenes" "${W:-128}" 64 "${REF_SPP:-4096}"
echo "== Fourier transport speed: spectral/spec32/fourier per SIMD level, kernels per level"
bash scripts/bench_fourier_speed.sh "$OUT/speed" 5 "128 256"
