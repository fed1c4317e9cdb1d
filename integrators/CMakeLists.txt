# Integrator plugins: one file per integrator, registered by name (HF_REGISTER_INTEGRATOR).
file(GLOB HF_INTEGRATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hf_integrators STATIC ${HF_INTEGRATOR_SOURCES})
# Every link of the registering libraries carries the WHOLE_ARCHIVE feature: CMake refuses an item
# linked both with and without it (static registrations need the whole archive).
target_link_libraries(hf_integrators PUBLIC "$<LINK_LIBRARY:WHOLE_ARCHIVE,hydra_core,hf_materials>" hf_scene_io hydra_fourier)

# Everything with its static registrations kept (whole-archive link).
add_library(hf_everything INTERFACE)
target_link_libraries(hf_everything INTERFACE
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,hf_integrators,hf_materials,hf_lights,hf_textures,hydra_core>"
  hf_scene_io hydra_fourier hf_external)
