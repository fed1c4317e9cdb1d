#!/usr/bin/env bash
# Fourier integrator measurements: Table 1, ΔE/PSNR against spp, ΔE against M, for scene 1, scene 2 and
# HydraCore3's spectral_cornell_conductor. Run on an idle machine after scripts/build.sh.
#   scripts/measure_fourier.sh [OUT=out/fourier] [W=128] [SPP=64] [REF_SPP=4096]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/fourier}; W=${2:-128}; SPP=${3:-64}; REF=${4:-4096}
B=${HF_BUILD_DIR:-build}
mkdir -p "$OUT"
for s in scene1_lamps scene2_peaks; do
  "$B/bench/bench_scenes" --scene scenes/fourier/$s.xml --out "$OUT/$s" --width "$W" --height "$W" \
      --spp "$SPP" --ref-spp "$REF" --experiments table,spp,m --repeats 2 | tee "$OUT/$s.log"
done
"$B/bench/bench_scenes" --scene scenes/hydracore3/test_spectral/spectral_cornell_conductor.xml \
    --scn-dir scenes/hydracore3 --out "$OUT/conductor" --width "$W" --height "$W" --spp "$SPP" \
    --ref-spp "$REF" --experiments table,m --repeats 2 | tee "$OUT/conductor.log"
/usr/bin/python3 scripts/plot_fourier.py "$OUT/scene1_lamps" "$OUT/scene2_peaks" "$OUT/conductor" | tee "$OUT/tables.md"
