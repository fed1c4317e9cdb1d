# Material plugins: one file per material, registered by name (HF_REGISTER_MATERIAL).
file(GLOB HF_MATERIAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hf_materials STATIC ${HF_MATERIAL_SOURCES})
target_link_libraries(hf_materials PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,hydra_core>" hydra_fourier)
