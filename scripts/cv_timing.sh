#!/usr/bin/env bash
# Cost of spectral_cv beside plain wavelength sampling and plain fourier (docs/spectral-cv.md):
# render time per camera sample (the render phase of the summary's `time` line / samples), REPEATS runs
# each, min and median. Wall-clock times: run it on an otherwise idle machine.
# usage: scripts/cv_timing.sh [REPEATS] [SPP]     (defaults 3 and 16)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=./build/tools/hydra-fourier
REP=${1:-3}
SPP=${2:-16}
mkdir -p out/cv_chart
CSV=out/cv_chart/cv_timing.csv
echo "scene,config,run,render_s,samples,ns_per_sample" > $CSV
configs=(
  "spectral (4 hero)|spectral"
  "spec32|spec32"
  "spectral_cv 12 lambda alpha=0|spectral_cv -D wavelength_count=12 -D alpha=0"
  "spectral_cv 4 + 4|spectral_cv -D wavelength_count=4"
  "spectral_cv 8 + 4|spectral_cv -D wavelength_count=8"
  "spectral_cv 8 + 4 tile alpha|spectral_cv -D wavelength_count=8 -D alpha_estimate=tile"
  "fourier 4 (rgb fb)|fourier -D coefficients=4 -D framebuffer=rgb"
  "fourier 12 (rgb fb)|fourier -D coefficients=12 -D framebuffer=rgb"
)
for scene in scenes/textures/spectral_chart_cie_fl11.xml scenes/cornell/cornell.xml; do
  for c in "${configs[@]}"; do
    name=${c%%|*}; args=${c#*|}
    for r in $(seq 1 $REP); do
      # shellcheck disable=SC2086
      line=$($BIN -in $scene -integrator $args -spp $SPP -width 128 -height 128 -out /tmp/cv_timing_$$.exr | grep -E "^time|^samples/s")
      t=$(echo "$line" | sed -n 's/^time .* \([0-9.]*\) render,.*/\1/p')
      n=$(echo "$line" | sed -n 's/.*(\([0-9]*\) samples).*/\1/p')
      echo "$scene,$name,$r,$t,$n,$(/usr/bin/python3 -c "print(round($t*1e9/$n,1))")" >> $CSV
    done
  done
done
rm -f /tmp/cv_timing_$$.exr
/usr/bin/python3 - $CSV <<'PY'
import csv, sys, statistics
from collections import defaultdict
d = defaultdict(list)
for r in csv.DictReader(open(sys.argv[1])):
    d[(r["scene"], r["config"])].append(float(r["ns_per_sample"]))
print("| scene | configuration | ns per camera sample (min) | median | runs |")
print("|---|---|---|---|---|")
for (s, c), v in d.items():
    print(f"| {s.split('/')[-1]} | {c} | {min(v)/1000:.2f} µs | {statistics.median(v)/1000:.2f} µs | {len(v)} |")
PY
