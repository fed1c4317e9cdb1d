#!/bin/bash
# The merge job of a split render (submitted by scripts/slurm/submit.sh, dependent on the whole
# array): merges the parts' exact sums into $HF_FINAL. For the fourier integrator with
# write_coefficients the coefficient EXRs are merged (exact) and the colour image is converted from
# the merged coefficients by HF_COLOR: both equal, bit for bit, what one process would have written.
# Environment: HF_EXE, HF_PARTS, HF_FINAL, HF_COLOR (default zeroth).
#SBATCH --job-name=hf-merge
set -euo pipefail
: "${HF_EXE:?}" "${HF_PARTS:?}" "${HF_FINAL:?}"
shopt -s nullglob
coeffs=("$HF_PARTS"/part_*.coeffs.exr)
images=()
for f in "$HF_PARTS"/part_*.exr; do
  [[ "$f" == *.coeffs.exr || "$f" == *.spectral.exr ]] || images+=("$f")
done
(( ${#images[@]} > 0 )) || { echo "no parts in $HF_PARTS" >&2; exit 1; }
stem="${HF_FINAL%.*}"
if (( ${#coeffs[@]} > 0 )); then
  "$HF_EXE" merge "${coeffs[@]}" -out "$stem.coeffs.exr"
  "$HF_EXE" convert "$stem.coeffs.exr" "$HF_FINAL" --color "${HF_COLOR:-zeroth}"
else
  "$HF_EXE" merge "${images[@]}" -out "$HF_FINAL"
fi
echo "merged ${#images[@]} parts -> $HF_FINAL"
