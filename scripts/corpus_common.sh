# Shared by scripts/run_hydra_corpus.sh and scripts/check_corpus_determinism.sh (sourced, not run):
# finding the HydraAPI-tests corpus, choosing its scenes, reading a reference image's size.

# corpus_dir SCRIPT DIR BIN: DIR is a checkout of HydraAPI-tests or its 3dsMaxTests folder; prints
# the absolute 3dsMaxTests folder, or says (as SCRIPT) what is wrong and fails.
corpus_dir() {
  local script=$1 dir=$2 bin=$3
  if [ -d "$dir/3dsMaxTests" ]; then dir="$dir/3dsMaxTests"; fi
  [ -d "$dir/Reference" ] || { echo "$script: $dir has no Reference/ folder (give HydraAPI-tests or its 3dsMaxTests)" >&2; return 1; }
  [ -x "$bin" ] || { echo "$script: $bin is not built (bash scripts/build.sh)" >&2; return 1; }
  (cd "$dir" && pwd)
}

# corpus_scenes DIR "PREFIXES": the scenes that have a statex_00001.xml and a Reference/<scene>.png,
# one name a line in the folder's order; with PREFIXES, only the names starting with one of them.
corpus_scenes() {
  local dir=$1 only=$2 scenedir scene keep p
  for scenedir in "$dir"/*/; do
    scene=$(basename "$scenedir")
    [ -f "$scenedir/statex_00001.xml" ] && [ -f "$dir/Reference/$scene.png" ] || continue
    if [ -n "$only" ]; then
      keep=0
      for p in $only; do case "$scene" in "$p"*) keep=1 ;; esac; done
      [ $keep = 1 ] || continue
    fi
    printf '%s\n' "$scene"
  done
}

# png_size FILE: "width height" from the PNG's IHDR chunk (no image library needed).
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{printf "%d %d\n", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'; }
