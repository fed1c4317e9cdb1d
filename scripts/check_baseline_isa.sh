#!/usr/bin/env bash
# The release binary stays baseline x86-64 (docs/benchmarks.md, hydra_fourier/simd.h): wider
# SIMD code may exist ONLY in the per-ISA kernel files, reached through the dispatch table.
#   scripts/check_baseline_isa.sh [BUILD_DIR=build]
# Checks, on the objects and the linked executable:
#  1. only hydra_fourier/kernels_avx2.cpp and kernels_avx512.cpp are compiled with -m flags;
#  2. no other object of the project contains a VEX/EVEX instruction (AVX, AVX2, FMA, AVX-512);
#  3. the two kernel objects define no global or weak symbol besides fillKernelsAvx2/Avx512, so no
#     inline function compiled with -mavx* can be picked by the linker for baseline code;
#  4. in bin/hydra-fourier every function containing a VEX/EVEX instruction has internal linkage
#     in hf::fourier's anonymous namespace (the kernels themselves), or is one of the
#     function-level dispatched kernels below.
# Function-level dispatch: hydra_core (which may not use hydra_fourier's kernel table) has two
# kernels in hydra_core/base/exact_sum.cpp, compiled with __attribute__((target("avx2"))) and
# __attribute__((target("avx512f,avx512vl"))), chosen by __builtin_cpu_supports. Such an object may hold VEX code only in functions of an anonymous
# namespace whose names end in Avx2 or Avx512 (the attribute applies to that function alone, so
# no inline or template copy in the object is compiled for the wider ISA).
# Exit 0 when all hold; 1 with the offenders listed. Not x86-64: nothing to check (exit 0).
set -euo pipefail
B=${1:-build}
[[ $(uname -m) == x86_64 ]] || { echo "check_baseline_isa: not x86-64, nothing to check"; exit 0; }
fail=0
fnlevel_objs='*/hydra_core.dir/base/exact_sum.cpp.o'
fnlevel_fns='hf::\(anonymous namespace\)::[A-Za-z0-9_]*(Avx2|Avx512)\('
vex='^[ ]*[0-9a-f]+:[ 	]+(v[a-z0-9]+|k[a-z]+[bwdq])[ 	].*%([xyz]mm[0-9]+|k[0-7])'
# 1. compile flags
wide_rules=$(awk '/^build .*\.o:/{o=$2; sub(/:$/, "", o)} /^[ ]+FLAGS = .*-m(avx|fma|arch)/{print o}' "$B/build.ninja" | sort -u)
for o in $wide_rules; do
  case "$o" in
    *hydra_fourier.dir/kernels_avx2.cpp.o|*hydra_fourier.dir/kernels_avx512.cpp.o) ;;
    *) echo "FAIL: $o is compiled with wider -m flags"; fail=1 ;;
  esac
done
[[ -n "$wide_rules" ]] || { echo "FAIL: no object compiled with -mavx2 (kernels missing?)"; fail=1; }
# 2. no VEX in other objects
nobj=0
while IFS= read -r -d '' o; do
  case "$o" in */kernels_avx2.cpp.o|*/kernels_avx512.cpp.o|*/_deps/*|*/CMakeFiles/3.*) continue ;; esac
  # shellcheck disable=SC2053
  if [[ $o == $fnlevel_objs ]]; then
    badfn=$(objdump -d -C --no-show-raw-insn "$o" |
            awk -v re="$vex" '/^[0-9a-f]+ <.*>:$/{fn=$0} $0 ~ re {c[fn]++} END{for (f in c) print f}' |
            grep -vE "$fnlevel_fns" || true)
    if [[ -n "$badfn" ]]; then echo "FAIL: $o: VEX/EVEX code outside its dispatched *Avx2/*Avx512 functions:"; echo "$badfn" | head; fail=1; fi
    continue
  fi
  nobj=$((nobj + 1))
  n=$(objdump -d --no-show-raw-insn "$o" | grep -cE "$vex" || true)
  if [[ $n != 0 ]]; then
    echo "FAIL: $o has $n VEX/EVEX instructions:"
    objdump -d -C --no-show-raw-insn "$o" | awk -v re="$vex" '/^[0-9a-f]+ <.*>:$/{fn=$0} $0 ~ re {print "   in " fn; exit}'
    fail=1
  fi
done < <(find "$B" -name '*.o' -print0)
# 3. kernel objects export only their fill function
for k in avx2 avx512; do
  o=$(find "$B" -name "kernels_$k.cpp.o" | head -1)
  [[ -n "$o" ]] || { echo "FAIL: kernels_$k.cpp.o not built"; fail=1; continue; }
  # DW.ref.__gxx_personality_v0 (type V) is a weak data word holding the address of the C++
  # exception personality routine, emitted by objects with exception landing pads (the sanitizer
  # build's instrumentation adds them): data, no code, so whichever copy the linker keeps brings no
  # wide instruction into baseline code.
  extra=$(nm -C --defined-only "$o" | awk '$2 ~ /^[A-Z]$/ || $2 ~ /^[uvw]$/' | grep -v "fillKernels" |
          grep -v -E '^[0-9a-f]+ V DW\.ref\.__gxx_personality_v0$' || true)
  if [[ -n "$extra" ]]; then echo "FAIL: $o defines global/weak symbols:"; echo "$extra" | head; fail=1; fi
done
# 4. the executable
exe="$B/tools/hydra-fourier"
if [[ -x "$exe" ]]; then
  bad=$(objdump -d -C --no-show-raw-insn "$exe" |
        awk -v re="$vex" '/^[0-9a-f]+ <.*>:$/{fn=$0} $0 ~ re {c[fn]++} END{for (f in c) print f}' |
        grep -v 'hf::fourier::(anonymous namespace)::' | grep -vE "$fnlevel_fns" || true)
  nfn=$(objdump -d -C --no-show-raw-insn "$exe" |
        awk -v re="$vex" '/^[0-9a-f]+ <.*>:$/{fn=$0} $0 ~ re {c[fn]++} END{n=0; for (f in c) n++; print n}')
  if [[ -n "$bad" ]]; then echo "FAIL: $exe: VEX/EVEX code outside the kernels:"; echo "$bad" | head -20; fail=1; fi
  echo "check_baseline_isa: $nobj baseline objects without VEX; $exe: $nfn functions with VEX/EVEX, all kernels"
else
  echo "check_baseline_isa: $exe not built (objects checked only)"
fi
[[ $fail == 0 ]] && echo "check_baseline_isa: OK (baseline x86-64 outside hydra_fourier/kernels_avx2.cpp, kernels_avx512.cpp and the dispatched *Avx2/*Avx512 functions of hydra_core/base/exact_sum.cpp)"
exit $fail
