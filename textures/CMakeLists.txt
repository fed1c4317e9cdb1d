# Procedural texture plugins: one file per texture, registered by name.
file(GLOB HF_TEXTURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hf_textures STATIC ${HF_TEXTURE_SOURCES})
target_link_libraries(hf_textures PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,hydra_core>")
