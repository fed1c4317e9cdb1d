# libFuzzer targets, one per reader (fuzz/fuzz_entries.h lists them). Built only with clang and
# -DHF_BUILD_FUZZERS=ON, in their own build folder: scripts/fuzz.sh configures build-fuzz with
# ASan + UBSan + -fsanitize=fuzzer-no-link for the whole project and links each target with
# -fsanitize=fuzzer.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HF_BUILD_FUZZERS needs clang (libFuzzer); configure with CMAKE_CXX_COMPILER=clang++-14")
endif()
set(HF_FUZZ_TARGETS scene_xml vsgf spd csv image4ub ies exr_coeffs spectral_exr gltf)
foreach(t ${HF_FUZZ_TARGETS})
  add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_target.cpp)
  target_compile_definitions(fuzz_${t} PRIVATE HF_FUZZ_TARGET="${t}")
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(fuzz_${t} PRIVATE hf_everything)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
list(TRANSFORM HF_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE HF_FUZZ_EXES)
add_custom_target(fuzzers DEPENDS ${HF_FUZZ_EXES})
