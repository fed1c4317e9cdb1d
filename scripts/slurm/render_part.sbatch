#!/bin/bash
# One task of a split render (submitted as a job array by scripts/slurm/submit.sh): renders samples
# A..B-1 of every pixel, task i of N taking the i-th of N equal sample ranges of HF_SPP, into
# $HF_PARTS/part_<i>.exr (and .coeffs.exr for the fourier integrator with write_coefficients).
# Environment (set by submit.sh): HF_EXE, HF_SPP, HF_TASKS, HF_PARTS (holding render_args: the
# render options, one argument per line).
#SBATCH --job-name=hf-render
set -euo pipefail
task=${SLURM_ARRAY_TASK_ID:?run as an array job (sbatch --array)}
: "${HF_EXE:?}" "${HF_SPP:?}" "${HF_TASKS:?}" "${HF_PARTS:?}"
chunk=$(( (HF_SPP + HF_TASKS - 1) / HF_TASKS ))
a=$(( task * chunk ))
b=$(( a + chunk < HF_SPP ? a + chunk : HF_SPP ))
if (( a >= b )); then
  echo "task $task: no samples left (spp $HF_SPP over $HF_TASKS tasks)"
  exit 0
fi
mapfile -t args < "$HF_PARTS/render_args"
threads=()
[[ -n "${SLURM_CPUS_PER_TASK:-}" ]] && threads=(--threads "$SLURM_CPUS_PER_TASK")
echo "task $task on $(hostname): samples $a..$((b - 1))"
exec "$HF_EXE" "${args[@]}" -spp "$HF_SPP" --spp-range "$a:$b" "${threads[@]}" \
  -out "$HF_PARTS/part_$(printf %04d "$task").exr"
