# Scene input and output: the scene description (scene_description.h) and one sub-folder per format
# (hydra/: Hydra XML, .vsgf, .spd, IES, render-settings sidecars; gltf/; image/: image and texture
# files, atomic output). Depends on the core and the plugin registries, never the other way.
file(GLOB_RECURSE HF_SCENE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hf_scene_io STATIC ${HF_SCENE_IO_SOURCES})
target_link_libraries(hf_scene_io PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,hydra_core>")
