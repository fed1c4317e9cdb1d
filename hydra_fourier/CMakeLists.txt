# Coefficient-space spectral library: pure math, no dependency on hydra_core.
file(GLOB HF_FOURIER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hydra_fourier STATIC ${HF_FOURIER_SOURCES})
target_include_directories(hydra_fourier PUBLIC ${CMAKE_SOURCE_DIR})
