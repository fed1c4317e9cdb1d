#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (and LeakSanitizer), in
# its own build folder (default build-asan; HF_ASAN_BUILD_DIR changes it). Debian's g++ and its
# libasan/libubsan (installed with g++ by scripts/setup.sh); -O2 -g with assertions on. Any sanitizer
# report fails the test that triggered it (halt_on_error; ASan exits with status 86, so a report
# is never mistaken for hydra-fourier's own error status 1 in the command-line tests).
# Third-party false positives are suppressed in scripts/sanitizers/ (documented there).
# .ci/run runs it after scripts/test.sh and the Slurm test (CI's last stage; HF_SKIP_SANITIZERS=1
# leaves it out). On 2 cores: cold build about 20 min, suite about 15 min (docs/benchmarks.md).
# HF_ASAN_JOBS: build jobs (default nproc; two instrumented compiles take at most 2.3 GiB).
#
#   bash scripts/test_sanitizers.sh [ctest args...]      e.g. -R 'MalformedInput|FuzzRegressions'
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
B=${HF_ASAN_BUILD_DIR:-build-asan}
# ccache when it is installed (a clean clone without it builds cold, about 18 min at -j2); the
# sanitizer flags are part of ccache's hash, so these objects never mix with ./build's.
if [ ! -f "$B/build.ninja" ]; then
  LAUNCH=()
  command -v ccache >/dev/null &&
    LAUNCH=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${LAUNCH[@]}" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g" \
    -DHF_SANITIZE=address,undefined -DHF_BUILD_BENCHMARKS=OFF >/dev/null
fi
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:exitcode=86:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$ROOT/scripts/sanitizers/ubsan.supp"
export LSAN_OPTIONS="suppressions=$ROOT/scripts/sanitizers/lsan.supp:print_suppressions=0"
start=$(date +%s)
cmake --build "$B" -j"${HF_ASAN_JOBS:-$(nproc)}"
built=$(date +%s)
cd "$B"
set +e
ctest --output-on-failure -j"$(nproc)" --timeout 1800 "$@"
rc=$?
set -e
end=$(date +%s)
echo "sanitizer suite: build $((built - start)) s, tests $((end - built)) s (ASan + UBSan + LSan, $B)"
exit $rc
