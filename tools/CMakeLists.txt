# The hydra-fourier executable: main.cpp (render CLI) plus sub-command files (*_command.cpp).
file(GLOB HF_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)
add_library(hf_commands STATIC ${HF_TOOL_SOURCES})
target_link_libraries(hf_commands PUBLIC hydra_core hydra_fourier hf_materials)
add_executable(hydra-fourier ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(hydra-fourier PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,hf_commands>" hf_everything)
