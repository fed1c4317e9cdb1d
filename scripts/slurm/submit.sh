#!/bin/bash
# Submits a split render to Slurm: a job array with one task per sample range and a merge job that
# runs when every task has succeeded. The merged image equals, bit for bit, the image one process
# would write with the same options (docs/cli.md, "Rendering on a Slurm cluster").
#
#   scripts/slurm/submit.sh -n TASKS -spp N -out DIR/IMAGE.exr [options] -- RENDER OPTIONS...
#
#   -n TASKS         array tasks (sample ranges); each renders ceil(N/TASKS) samples per pixel
#   -spp N           samples per pixel of the whole render
#   -out FILE.exr    the merged image (FILE.coeffs.exr too for fourier with write_coefficients);
#                    the parts and logs go to FILE.parts/
#   --exe PATH       hydra-fourier on the compute nodes (default: the one in PATH, else ./build's)
#   --color METHOD   colour conversion of merged coefficients (default: the -D color= of the
#                    render options, else zeroth)
#   --sbatch ARGS    extra sbatch arguments for every job (e.g. "--partition=gpu --time=4:00:00")
#   --cpus N         cpus per array task (--cpus-per-task; the render uses that many threads)
#   --wait           wait for the merge job and exit with its status
#   RENDER OPTIONS   everything hydra-fourier takes (-in scene.xml -integrator ... -D ...), but
#                    -out, -spp and --spp-range, which this script sets
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
usage() { sed -n '2,23p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 2; }
tasks="" spp="" out="" exe="" color="" extra="" cpus="" wait=0
while (( $# )); do
  case "$1" in
    -n) tasks=$2; shift 2 ;;
    -spp|--spp) spp=$2; shift 2 ;;
    -out|--out) out=$2; shift 2 ;;
    --exe) exe=$2; shift 2 ;;
    --color) color=$2; shift 2 ;;
    --sbatch) extra=$2; shift 2 ;;
    --cpus) cpus=$2; shift 2 ;;
    --wait) wait=1; shift ;;
    --) shift; break ;;
    -h|--help) usage ;;
    *) echo "submit.sh: unknown option '$1' (render options go after --)" >&2; usage ;;
  esac
done
[[ "$tasks" =~ ^[1-9][0-9]*$ && "$spp" =~ ^[1-9][0-9]*$ && -n "$out" ]] || usage
[[ "$out" == *.exr ]] || { echo "submit.sh: -out must be an .exr file" >&2; exit 2; }
for a in "$@"; do
  case "$a" in -out|--out|-spp|--spp|--spp-range|-spp-range|--spp=*|--out=*|--spp-range=*)
    echo "submit.sh: '$a' is set by submit.sh; leave it out of the render options" >&2; exit 2 ;;
  esac
done
if [[ -z "$exe" ]]; then
  exe=$(command -v hydra-fourier || true)
  [[ -n "$exe" ]] || exe="$here/../../build/tools/hydra-fourier"
fi
exe="$(cd "$(dirname "$exe")" && pwd)/$(basename "$exe")"
[[ -x "$exe" ]] || { echo "submit.sh: $exe is not an executable" >&2; exit 2; }
if [[ -z "$color" ]]; then
  color=zeroth
  prev=""
  for a in "$@"; do
    [[ "$prev" == "-D" && "$a" == color=* ]] && color=${a#color=}
    [[ "$a" == -Dcolor=* ]] && color=${a#-Dcolor=}
    prev=$a
  done
fi
mkdir -p "$(dirname "$out")"
out="$(cd "$(dirname "$out")" && pwd)/$(basename "$out")"
parts="${out%.exr}.parts"
rm -rf "$parts"
mkdir -p "$parts"
printf '%s\n' "$@" > "$parts/render_args"
cpuArgs=()
[[ -n "$cpus" ]] && cpuArgs=(--cpus-per-task="$cpus")
# shellcheck disable=SC2086
array=$(sbatch --parsable $extra "${cpuArgs[@]}" --array="0-$((tasks - 1))" --output="$parts/part_%a.log" \
  --chdir="$parts" --export="ALL,HF_EXE=$exe,HF_SPP=$spp,HF_TASKS=$tasks,HF_PARTS=$parts" "$here/render_part.sbatch")
array=${array%%;*}
# shellcheck disable=SC2086
merge=$(sbatch --parsable $extra --dependency="afterok:$array" --kill-on-invalid-dep=yes --output="$parts/merge.log" \
  --chdir="$parts" --export="ALL,HF_EXE=$exe,HF_PARTS=$parts,HF_FINAL=$out,HF_COLOR=$color" "$here/merge.sbatch")
merge=${merge%%;*}
echo "render: array job $array ($tasks tasks of $(( (spp + tasks - 1) / tasks )) spp), merge: job $merge -> $out"
echo "logs: $parts/part_<task>.log, $parts/merge.log"
if (( wait )); then
  while :; do
    state=$(scontrol show job "$merge" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1)
    case "$state" in
      COMPLETED) echo "merge job $merge completed: $out"; exit 0 ;;
      FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE|PREEMPTED)
        echo "merge job $merge: $state (see $parts/*.log)" >&2; exit 1 ;;
      "") echo "merge job $merge is no longer known to Slurm (see $parts/merge.log)" >&2
          [[ -f "$out" ]] && exit 0 || exit 1 ;;
    esac
    sleep 1
  done
fi
