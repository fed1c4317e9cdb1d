# Integrator plugins: one file per integrator, registered by name (HF_REGISTER_INTEGRATOR).
file(GLOB HF_INTEGRATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hf_integrators STATIC ${HF_INTEGRATOR_SOURCES})
target_link_libraries(hf_integrators PUBLIC hydra_core hydra_fourier hf_materials)

# Everything with its static registrations kept (whole-archive link).
add_library(hf_everything INTERFACE)
target_link_libraries(hf_everything INTERFACE
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,hf_integrators,hf_materials,hydra_core>" hydra_fourier hf_external)
