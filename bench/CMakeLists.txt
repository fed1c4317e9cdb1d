# Google Benchmark programs: one executable per bench_*.cpp.
file(GLOB HF_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${HF_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(name MATCHES "^bench_fourier")
    target_link_libraries(${name} PRIVATE hydra_fourier benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE hf_everything benchmark::benchmark)
  endif()
  target_compile_definitions(${name} PRIVATE HF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

# Measurement programs that reuse the tests' scenes and helpers (tests/*/…_scenes.h, …_cases.h):
# they print what the tests' bounds were derived from (docs/contributing.md). Not run by ctest.
file(GLOB HF_MEASURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/measure_*.cpp)
if(NOT TARGET GTest::gtest)
  set(HF_MEASURE_SOURCES "")  # they use the tests' helpers, which need GoogleTest
endif()
foreach(src ${HF_MEASURE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hf_everything GTest::gtest)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HF_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HF_BINARY_DIR="${CMAKE_BINARY_DIR}")
endforeach()
