# Coefficient-space spectral library: pure math, no dependency on hydra_core.
file(GLOB HF_FOURIER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Wider SIMD kernels (simd.h): only these two files get -m flags, so the library and everything
# linked with it stay baseline x86-64; simd.cpp calls them only on a CPU that runs them.
set(HF_FOURIER_WIDE ${CMAKE_CURRENT_SOURCE_DIR}/kernels_avx2.cpp ${CMAKE_CURRENT_SOURCE_DIR}/kernels_avx512.cpp)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(HF_FOURIER_X86 ON)
else()
  set(HF_FOURIER_X86 OFF)
  list(REMOVE_ITEM HF_FOURIER_SOURCES ${HF_FOURIER_WIDE})
endif()
add_library(hydra_fourier STATIC ${HF_FOURIER_SOURCES})
target_include_directories(hydra_fourier PUBLIC ${CMAKE_SOURCE_DIR})
if(HF_FOURIER_X86)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx2;-mfma;-mavx512f;-mavx512vl;-mavx512bw;-mavx512dq")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/simd.cpp PROPERTIES COMPILE_DEFINITIONS HF_FOURIER_WIDE_KERNELS)
endif()
