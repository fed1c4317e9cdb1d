#!/usr/bin/env bash
# libFuzzer campaign over hydra-fourier's file readers (fuzz/fuzz_entries.h): builds the targets in
# their own build folder with clang-14 (ASan + UBSan + libFuzzer, plus source-based coverage), seeds
# each from the shipped scenes, runs each for a fixed time and prints executions, libFuzzer's
# cov/ft and the line coverage per reader (llvm-cov).
#
#   bash scripts/fuzz.sh [--setup] [--build-only] [-t SECONDS] [TARGET...]
#
#   --setup        install the packages first (scripts/setup.sh: clang-14 libclang-rt-14-dev llvm-14)
#   --build-only   configure and build, make the seeds, do not fuzz
#   -t SECONDS     time per target (default 60)
#   TARGET         scene_xml vsgf spd csv image4ub ies exr_coeffs spectral_exr gltf (default: all)
#
# Environment: HF_FUZZ_BUILD_DIR (default build-fuzz), HF_FUZZ_OUT (default out/fuzz). The corpus
# grows across runs in $HF_FUZZ_OUT/corpus/<target>; crashing inputs land in
# $HF_FUZZ_OUT/artifacts/<target>/ — minimise them (fuzz_<target> -minimize_crash=1 FILE), fix the
# reader and copy them to tests/data/fuzz_regressions/<target>/ (replayed by tests_core,
# FuzzRegressions.*). Results: $HF_FUZZ_OUT/summary.csv and coverage.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
B=${HF_FUZZ_BUILD_DIR:-build-fuzz}
OUT=${HF_FUZZ_OUT:-out/fuzz}
SECONDS_PER=60
BUILD_ONLY=0
ALL=(scene_xml vsgf spd csv image4ub ies exr_coeffs spectral_exr gltf)
TARGETS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --setup)
      bash scripts/setup.sh
      shift ;;
    --build-only) BUILD_ONLY=1; shift ;;
    -t) SECONDS_PER=$2; shift 2 ;;
    -h|--help) sed -n 2,21p "$0"; exit 0 ;;
    *) TARGETS+=("$1"); shift ;;
  esac
done
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")
for t in "${TARGETS[@]}"; do
  [[ " ${ALL[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t' (targets: ${ALL[*]})" >&2; exit 2; }
done
for tool in clang++-14 clang-14 llvm-profdata-14 llvm-cov-14; do
  command -v $tool >/dev/null || { echo "fuzz.sh: $tool missing; run: bash scripts/fuzz.sh --setup" >&2; exit 1; }
done
[ -n "$(ls /usr/lib/llvm-14/lib/clang/14*/lib/linux/libclang_rt.fuzzer-x86_64.a 2>/dev/null)" ] ||
  { echo "fuzz.sh: libclang-rt-14-dev (libFuzzer) missing; run: bash scripts/fuzz.sh --setup" >&2; exit 1; }

# ---- build (ASan + UBSan + libFuzzer instrumentation + coverage mapping, whole project)
LAUNCH=()
command -v ccache >/dev/null && LAUNCH=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
if [ ! -f "$B/build.ninja" ]; then
  cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 "${LAUNCH[@]}" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DHF_SANITIZE=address,undefined \
    -DHF_INSTRUMENT="-fsanitize=fuzzer-no-link;-fprofile-instr-generate;-fcoverage-mapping" \
    -DHF_BUILD_TESTS=OFF -DHF_BUILD_BENCHMARKS=OFF -DHF_BUILD_FUZZERS=ON >/dev/null
fi
cmake --build "$B" --target hydra-fourier $(printf 'fuzz_%s ' "${TARGETS[@]}")

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:allocator_may_return_null=0:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LLVM_PROFILE_FILE=/dev/null  # no profile from the seed render and the fuzzing itself

# ---- seeds from the shipped scenes and data (regenerated every run; small files only)
S="$OUT/seeds"
rm -rf "$S"
mkdir -p "$S"
seed() {  # seed TARGET FILE...
  local t=$1; shift
  mkdir -p "$S/$t"
  for f in "$@"; do
    local name=${f#./}
    [[ "$name" == /* ]] && name=$(basename "$name")
    [ -f "$f" ] && [ "$(stat -c %s "$f")" -le 262144 ] && cp "$f" "$S/$t/$(echo "$name" | tr '/' '_')"
  done
  return 0
}
# Scenes carry the folder their relative paths resolve against (fuzz_entries.h, sceneXml).
mkdir -p "$S/scene_xml"
for f in $(find scenes -name '*.xml' | sort); do
  d=$(dirname "${f#scenes/}")
  case "$d" in hydracore3/test_spectral) d=hydracore3 ;; esac  # run with -scn_dir scenes/hydracore3
  { echo "<!--hf-fuzz-root:$d-->"; cat "$f"; } >"$S/scene_xml/$(echo "${f#scenes/}" | tr '/' '_')"
done
seed vsgf $(find scenes tests/data -name '*.vsgf' | sort)
seed spd $(find scenes data -name '*.spd' | sort)
seed csv $(find data scenes -name '*.csv' | sort | head -40)
seed image4ub $(find scenes -name '*.image4ub' | sort)
seed ies $(find scenes data tests/data -name '*.ies' | sort)
seed gltf $(find scenes tests/data -name '*.gltf' -o -name '*.glb' | sort)
# Coefficient and spectral EXRs from a tiny fourier render of the embedded Cornell box.
TMPR=$(mktemp -d)
"$B/tools/hydra-fourier" -integrator fourier -D coefficients=4 -D write_coefficients=true \
  -width 3 -height 2 -spp 1 --quiet -out "$TMPR/seed.exr" >/dev/null
"$B/tools/hydra-fourier" -integrator fourier -D coefficients=12 -D write_coefficients=true \
  -width 2 -height 2 -spp 1 --quiet -out "$TMPR/seed12.exr" >/dev/null
seed exr_coeffs "$TMPR/seed.coeffs.exr" "$TMPR/seed12.coeffs.exr"
seed spectral_exr "$TMPR/seed.spectral.exr"
rm -rf "$TMPR"
for t in "${ALL[@]}"; do  # hand-written seeds for variants the shipped files lack
  [ -d "fuzz/seeds/$t" ] && seed "$t" fuzz/seeds/$t/*
done
if [ -d tests/data/fuzz_regressions ]; then  # earlier findings are good seeds too
  for t in "${ALL[@]}"; do
    [ -d "tests/data/fuzz_regressions/$t" ] && seed "$t" tests/data/fuzz_regressions/$t/*
  done
fi
for t in "${TARGETS[@]}"; do echo "seeds $t: $(ls "$S/$t" 2>/dev/null | wc -l) files"; done
[ "$BUILD_ONLY" = 1 ] && exit 0

# ---- fuzz each target for a fixed time
mkdir -p "$OUT"
echo "target,seconds,executions,exec_per_s,cov,ft,corpus,crashes,line_coverage_percent" >"$OUT/summary.csv"
: >"$OUT/coverage.txt"
declare -A SRC=(
  [scene_xml]=scene_io/builder/scene.cpp [vsgf]=scene_io/hydra/vsgf.cpp [spd]=scene_io/hydra/spectrum_files.cpp
  [csv]=scene_io/hydra/spectrum_files.cpp [image4ub]=scene_io/image/texture_files.cpp [ies]=scene_io/hydra/ies.cpp
  [exr_coeffs]=integrators/fourier_common.cpp [spectral_exr]=scene_io/image/spectral_texture_files.cpp
  [gltf]=scene_io/gltf/gltf_loader.cpp)
declare -A MAXLEN=([scene_xml]=65536 [vsgf]=65536 [image4ub]=65536 [exr_coeffs]=8192 [spectral_exr]=16384 [gltf]=65536)
fail=0
for t in "${TARGETS[@]}"; do
  C="$OUT/corpus/$t"; A="$OUT/artifacts/$t"; L="$OUT/logs/$t.log"
  mkdir -p "$C" "$A" "$(dirname "$L")"
  echo "== fuzz_$t for ${SECONDS_PER}s"
  touch "$OUT/logs/$t.start"
  set +e
  (cd "$OUT" && "$ROOT/$B/fuzz/fuzz_$t" -max_total_time="$SECONDS_PER" -timeout=10 -rss_limit_mb=2048 \
      -malloc_limit_mb=1024 -max_len="${MAXLEN[$t]:-16384}" -print_final_stats=1 \
      -artifact_prefix="$ROOT/$A/" "$ROOT/$C" "$ROOT/$S/$t") >"$L" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$L" | grep -o '[0-9]*$' || echo 0)
  last=$(grep -E '^#[0-9]+' "$L" | tail -1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*' || echo 0)
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*' || echo 0)
  ncorp=$(ls "$C" | wc -l)
  crashes=$(find "$A" -type f -newer "$OUT/logs/$t.start" | wc -l)  # new findings of this run
  if [ $rc -ne 0 ]; then fail=1; echo "   FINDING (exit $rc): see $L and $A/"; grep -E 'ERROR|VIOLATION|runtime error|terminate' "$L" | head -3; fi
  # Line coverage of the reader's source file(s) reached by the corpus (replayed with profiling on).
  P="$OUT/logs/$t.profraw"
  rm -f "$P"
  (cd "$OUT" && LLVM_PROFILE_FILE="$ROOT/$P" "$ROOT/$B/fuzz/fuzz_$t" -runs=0 "$ROOT/$C" "$ROOT/$S/$t") >/dev/null 2>&1 || true
  pct=""
  if [ -s "$P" ]; then
    llvm-profdata-14 merge -sparse "$P" -o "$OUT/logs/$t.profdata"
    rep=$(llvm-cov-14 report "$B/fuzz/fuzz_$t" -instr-profile="$OUT/logs/$t.profdata" 2>/dev/null || true)
    # Columns: file, regions, missed, cover, functions, missed, executed, lines, missed, cover, ...
    { echo "== $t"; echo "$rep" | awk -v f="${SRC[$t]}" 'NR <= 2 || $1 == f || $1 ~ /^(scene_io|integrators)\/.*\.cpp$/'; } >>"$OUT/coverage.txt"
    pct=$(echo "$rep" | awk -v f="${SRC[$t]}" '$1 == f {print $10}' | head -1)
  fi
  echo "   executions $execs ($((execs / (SECONDS_PER > 0 ? SECONDS_PER : 1)))/s), cov $cov, ft $ft, corpus $ncorp, crashes $crashes, lines ${pct:-?} of ${SRC[$t]}"
  echo "$t,$SECONDS_PER,$execs,$((execs / (SECONDS_PER > 0 ? SECONDS_PER : 1))),$cov,$ft,$ncorp,$crashes,${pct%\%}" >>"$OUT/summary.csv"
done
echo "summary: $OUT/summary.csv, per-file coverage: $OUT/coverage.txt"
exit $fail
