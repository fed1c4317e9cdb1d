#!/usr/bin/env bash
# The paper's Figure 11 for the control-variate experiment (docs/spectral-cv.md): the ColorChecker
# chart scene (scenes/textures/spectral_chart_<lamp>.xml) under two lamps with peaks, rendered at a
# low sample count by every method, each compared (hydra-fourier compare: mean CIE76 ΔE per pixel)
# against a spec32 reference; a grid image out/cv_chart/cv_chart_renders.png.
# usage: scripts/cv_chart_render.sh [SPP] [REF_SPP]    (defaults 2 and 128; run it under the build lock)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=./build/tools/hydra-fourier
SPP=${1:-2}
REF=${2:-128}
OUT=out/cv_chart/renders
mkdir -p "$OUT"
W=192 H=144
: > "$OUT/de.txt"
for lamp in cie_fl11 nist_mercury; do
  scene=scenes/textures/spectral_chart_$lamp.xml
  for ext in exr png; do
    $BIN -in $scene -integrator spec32 -spp $REF -width $W -height $H -out "$OUT/${lamp}_reference.$ext" --quiet
  done
  run() {  # name integrator -D...
    local name=$1 integ=$2; shift 2
    for ext in exr png; do  # the same render (same seed) twice: EXR to measure, PNG to show
      $BIN -in $scene -integrator $integ "$@" -spp $SPP -width $W -height $H -out "$OUT/${lamp}_${name}.$ext" --quiet
    done
    local de
    de=$($BIN compare "$OUT/${lamp}_reference.exr" "$OUT/${lamp}_${name}.exr" --json | /usr/bin/python3 -c 'import json,sys; d=json.load(sys.stdin); print(d["mean_delta_e"])')
    echo "$lamp $name $de" | tee -a "$OUT/de.txt"
  }
  run uniform12 spectral_cv -D wavelength_sampler=uniform -D wavelength_count=12 -D alpha=0
  run stratified12 spectral_cv -D wavelength_sampler=stratified -D wavelength_count=12 -D alpha=0
  run hero12 spectral_cv -D wavelength_sampler=hero -D wavelength_count=12 -D alpha=0
  run fourier12 fourier -D coefficients=12
  run cv_uniform8+4 spectral_cv -D wavelength_sampler=uniform -D wavelength_count=8 -D coefficients=4
  run cv_stratified8+4 spectral_cv -D wavelength_sampler=stratified -D wavelength_count=8 -D coefficients=4
  run cv_hero8+4 spectral_cv -D wavelength_sampler=hero -D wavelength_count=8 -D coefficients=4
done
/usr/bin/python3 - "$OUT" <<'PY'
import sys, os, subprocess
out = sys.argv[1]
import matplotlib; matplotlib.use("Agg")
import matplotlib.pyplot as plt
de = {}
for line in open(os.path.join(out, "de.txt")):
    l, n, v = line.split()
    de[(l, n)] = float(v)
names = ["reference", "uniform12", "stratified12", "hero12", "fourier12", "cv_uniform8+4", "cv_stratified8+4", "cv_hero8+4"]
lamps = ["cie_fl11", "nist_mercury"]
fig, axs = plt.subplots(len(lamps), len(names), figsize=(2.6 * len(names), 2.3 * len(lamps)))
for i, l in enumerate(lamps):
    for j, n in enumerate(names):
        png = os.path.join(out, f"{l}_{n}.png")
        axs[i][j].imshow(plt.imread(png))
        axs[i][j].set_xticks([]); axs[i][j].set_yticks([])
        t = n if n == "reference" else f"{n}\nmean ΔE {de[(l, n)]:.2f}"
        axs[i][j].set_title(t, fontsize=8)
    axs[i][0].set_ylabel(l)
fig.tight_layout()
fig.savefig(os.path.join(os.path.dirname(out), "cv_chart_renders.png"), dpi=80)
print("wrote", os.path.join(os.path.dirname(out), "cv_chart_renders.png"))
PY
