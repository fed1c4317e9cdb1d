#!/usr/bin/env bash
# Determinism check over the public Hydra scene corpus (HydraAPI-tests 3dsMaxTests, docs/corpus.md):
# every scene is rendered twice per integrator with the same seed, once with --threads 1 and once
# with --threads 2 (two separate processes, so run-to-run and thread-count dependence both show),
# and the two images are compared value for value (`hydra-fourier compare --exact`; the EXR files
# themselves differ only in their capDate header).
#
#   scripts/check_corpus_determinism.sh DIR [--div 8] [--spp 8] [--seed 1]
#                                       [--integrators "spectral spec32 fourier"] [--only "004 328 ..."]
#                                       [--out out/corpus_determinism] [--bin PATH]
#
# DIR: a checkout of HydraAPI-tests or its 3dsMaxTests folder (nothing of it is copied).
#   --div N         render at the reference image's size / N (default 8)
#   --spp N         samples per pixel (default 8)
#   --seed S        the seed of both renders (default 1)
#   --integrators   default "spectral spec32 fourier" (those of scripts/run_hydra_corpus.sh)
#   --only          scene name prefixes (default: every scene)
#   --out           output folder: <scene>/<integrator>.t1.exr, .t2.exr, logs, and report.tsv
#   --bin           the hydra-fourier executable (default build/tools/hydra-fourier)
# Environment: HF_LOCK, when set, is a command that prefixes the work of each scene (for example a
# wrapper that serialises jobs on a machine others use too).
# Prints one line per scene and integrator (identical / DIFFERENT with the first differing value /
# does not load / failed) and a summary; exit status 1 when any pair differs or a render fails.
set -euo pipefail
# shellcheck source=scripts/corpus_common.sh
source "$(dirname "$0")/corpus_common.sh"

one_scene() {
  local scene=$1 xml=$2 sd=$3 w=$4 h=$5 integ a b res
  if ! "$BIN" validate "$xml" >"$sd/validate.out" 2>"$sd/validate.err"; then
    for integ in $INTEGRATORS; do
      printf '%s\t%s\tdoes not load: %s\n' "$scene" "$integ" "$(tail -1 "$sd/validate.err")"
    done
    return 0
  fi
  for integ in $INTEGRATORS; do
    res=""
    for t in 1 2; do
      if ! "$BIN" -in "$xml" -out "$sd/$integ.t$t.exr" -width "$w" -height "$h" -spp "$SPP" --seed "$SEED" \
          --threads "$t" --quiet -integrator "$integ" >"$sd/$integ.t$t.log" 2>&1; then
        res="failed (--threads $t): $(tail -1 "$sd/$integ.t$t.log")"
        break
      fi
    done
    if [ -z "$res" ]; then
      if a=$("$BIN" compare "$sd/$integ.t1.exr" "$sd/$integ.t2.exr" --exact 2>&1); then
        res="identical"
      else
        res="DIFFERENT: $a"
      fi
    fi
    printf '%s\t%s\t%s\n' "$scene" "$integ" "$res"
  done
}

if [ "${HF_DET_SCENE_WORKER:-}" = 1 ]; then
  one_scene "$@"
  exit 0
fi

usage() { sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[ $# -ge 1 ] || usage
DIR=""
DIV=8
SPP=8
SEED=1
INTEGRATORS="spectral spec32 fourier"
ONLY=""
OUT=out/corpus_determinism
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN="$ROOT/build/tools/hydra-fourier"
while [ $# -gt 0 ]; do
  case "$1" in
    --div) DIV=$2; shift; [ "$DIV" -ge 1 ] 2>/dev/null || { echo "check_corpus_determinism.sh: --div needs a positive integer" >&2; exit 2; } ;;
    --spp) SPP=$2; shift ;;
    --seed) SEED=$2; shift ;;
    --integrators) INTEGRATORS=$2; shift ;;
    --only) ONLY=$2; shift ;;
    --out) OUT=$2; shift ;;
    --bin) BIN=$2; shift ;;
    -h|--help) usage ;;
    -*) echo "check_corpus_determinism.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$DIR" ] || { echo "check_corpus_determinism.sh: more than one DIR" >&2; exit 2; }; DIR=$1 ;;
  esac
  shift
done
[ -n "$DIR" ] || usage
DIR=$(corpus_dir check_corpus_determinism.sh "$DIR" "$BIN")
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
LOCK=${HF_LOCK:-}

report="$OUT/report.tsv"
: >"$report"
mapfile -t scenes < <(corpus_scenes "$DIR" "$ONLY")
for scene in "${scenes[@]}"; do
  scenedir="$DIR/$scene/"
  xml="$scenedir/statex_00001.xml"
  ref="$DIR/Reference/$scene.png"
  sd="$OUT/$scene"
  mkdir -p "$sd"
  read -r rw rh < <(png_size "$ref")
  w=$(( (rw + DIV - 1) / DIV )); h=$(( (rh + DIV - 1) / DIV ))
  if [ -n "$LOCK" ]; then
    HF_DET_SCENE_WORKER=1 BIN="$BIN" SPP="$SPP" SEED="$SEED" INTEGRATORS="$INTEGRATORS" \
      $LOCK bash "$0" "$scene" "$xml" "$sd" "$w" "$h" | tee -a "$report"
  else
    one_scene "$scene" "$xml" "$sd" "$w" "$h" | tee -a "$report"
  fi
done
n=$(wc -l <"$report")
same=$(awk -F'\t' '$3 == "identical"' "$report" | wc -l)
diff=$(awk -F'\t' '$3 ~ /^DIFFERENT/' "$report" | wc -l)
noload=$(awk -F'\t' '$3 ~ /^does not load/' "$report" | wc -l)
failed=$(awk -F'\t' '$3 ~ /^failed/' "$report" | wc -l)
echo "determinism (reference size / $DIV, $SPP spp, seed $SEED, --threads 1 vs 2): $n render pairs, $same identical, $diff different, $failed failed, $noload do not load" >&2
[ "$diff" = 0 ] && [ "$failed" = 0 ]
