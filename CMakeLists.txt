cmake_minimum_required(VERSION 3.22)
project(hydra_fourier VERSION 0.9.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
# -O3 with native-independent but vector-friendly flags; CI and users build on x86-64 with AVX2 not guaranteed
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
option(HF_NATIVE "Build with -march=native" OFF)
if(HF_NATIVE)
  add_compile_options(-march=native)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Instrumented builds, each in its own build folder: scripts/test_sanitizers.sh (-DHF_SANITIZE=
# address,undefined: the whole test suite under ASan + UBSan) and scripts/fuzz.sh (clang, plus
# -DHF_INSTRUMENT="-fsanitize=fuzzer-no-link;..."). The build-time tool rgb2spec_opt stays
# uninstrumented (hydra_core/CMakeLists.txt).
set(HF_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
set(HF_INSTRUMENT "" CACHE STRING "Extra instrumentation flags for every target (;-separated)")
if(HF_SANITIZE)
  add_compile_options(-fsanitize=${HF_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HF_SANITIZE})
endif()
if(HF_INSTRUMENT)
  add_compile_options(${HF_INSTRUMENT})
  add_link_options(${HF_INSTRUMENT})
endif()

option(HF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HF_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HF_BUILD_FUZZERS "Build the libFuzzer targets (clang only; scripts/fuzz.sh)" OFF)

add_subdirectory(external)      # find_package glue for the Debian packages
add_subdirectory(hydra_fourier) # coefficient-space library (no dependency on hydra_core)
add_subdirectory(hydra_core)    # renderer core
add_subdirectory(scene_io)      # scene description and file formats (Hydra XML, glTF, images)
add_subdirectory(lights)        # light plugins
add_subdirectory(textures)      # procedural texture plugins
add_subdirectory(materials)     # material plugins (whole-archive: static registration survives linking)
add_subdirectory(integrators)   # integrator plugins
add_subdirectory(tools)         # the hydra-fourier executable and its sub-commands

if(HF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(HF_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(HF_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
