# The renderer core, one sub-folder per part (docs/architecture.md). Knows nothing of Fourier
# coefficients nor of file formats (those are scene_io/).
file(GLOB_RECURSE HF_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# RGB -> spectrum sigmoid-polynomial table (Jakob & Hanika 2019), computed at build time by the
# project's own optimiser (tools/rgb2spec_opt.cpp) and embedded into the library with .incbin.
set(HF_RGB2SPEC_TABLE ${CMAKE_BINARY_DIR}/generated/rgb2spec_srgb.bin)
add_executable(rgb2spec_opt ${CMAKE_SOURCE_DIR}/tools/rgb2spec_opt.cpp ${CMAKE_CURRENT_SOURCE_DIR}/spectra/cie_data.cpp)
target_include_directories(rgb2spec_opt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rgb2spec_opt PRIVATE TBB::tbb)
# A build-time tool: never instrumented (under a sanitizer the table fit takes many minutes).
set_property(TARGET rgb2spec_opt PROPERTY COMPILE_OPTIONS -O3)
set_property(TARGET rgb2spec_opt PROPERTY LINK_OPTIONS "")
add_custom_command(OUTPUT ${HF_RGB2SPEC_TABLE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/generated
  COMMAND rgb2spec_opt 64 ${HF_RGB2SPEC_TABLE}
  DEPENDS rgb2spec_opt
  COMMENT "Fitting the sRGB -> sigmoid-polynomial table (64^3 x 3)")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/spectra/rgb2spec_table.S PROPERTIES
  OBJECT_DEPENDS ${HF_RGB2SPEC_TABLE} COMPILE_DEFINITIONS "HF_RGB2SPEC_TABLE=\"${HF_RGB2SPEC_TABLE}\"")
enable_language(ASM)

add_library(hydra_core STATIC ${HF_CORE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/spectra/rgb2spec_table.S)
target_include_directories(hydra_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(hydra_core PUBLIC hf_external)
target_compile_definitions(hydra_core PUBLIC HF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
