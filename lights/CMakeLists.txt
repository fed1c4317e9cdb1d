# Light plugins: one file per light type, registered by name (HF_REGISTER_LIGHT).
file(GLOB HF_LIGHT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hf_lights STATIC ${HF_LIGHT_SOURCES})
target_link_libraries(hf_lights PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,hydra_core>" hf_scene_io)
