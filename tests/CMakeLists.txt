# One GoogleTest executable per sub-folder of tests/, so an area can be built and run on its own:
#   tests/fourier   -> tests_fourier   (links hydra_fourier only: the library stands alone)
#   tests/<other>   -> tests_<other>   (links everything, plugins included)
include(GoogleTest)
file(GLOB HF_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${HF_TEST_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(area ${dir} NAME)
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(srcs)
      add_executable(tests_${area} ${srcs})
      if(area STREQUAL "fourier")
        target_link_libraries(tests_${area} PRIVATE hydra_fourier GTest::gtest_main)
      else()
        target_link_libraries(tests_${area} PRIVATE hf_everything GTest::gtest_main)
      endif()
      target_include_directories(tests_${area} PRIVATE ${CMAKE_SOURCE_DIR})
      target_compile_definitions(tests_${area} PRIVATE HF_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        HF_BINARY_DIR="${CMAKE_BINARY_DIR}")
      gtest_discover_tests(tests_${area} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
        PROPERTIES TIMEOUT 900)
    endif()
  endif()
endforeach()

# tests_architecture also compiles the worked examples of docs/architecture.md (docs/examples/*.cpp:
# an integrator, a material, a light, a procedural texture, a sub-command, an input format) and
# checks that the page quotes them as they are.
if(TARGET tests_architecture)
  file(GLOB HF_DOC_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/docs/examples/*.cpp)
  target_sources(tests_architecture PRIVATE ${HF_DOC_EXAMPLES})
endif()

# tests_core runs the hydra-fourier executable (tests/core/test_cli.cpp): build it first.
if(TARGET tests_core AND TARGET hydra-fourier)
  add_dependencies(tests_core hydra-fourier)
endif()

# The release binary stays baseline x86-64: VEX/EVEX code only in the per-ISA kernel files
# (scripts/check_baseline_isa.sh inspects the objects and the linked hydra-fourier).
if(TARGET hydra-fourier AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_test(NAME BaselineIsa.OnlyKernelFilesUseWiderSimd
           COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_baseline_isa.sh ${CMAKE_BINARY_DIR})
endif()

# The repository check (scripts/check_repository.py; docs/contributing.md): links and docs/ mentions
# resolve, no absolute development-machine path or lock wrapper, no dates or commit hashes in the
# docs, no committed run outputs, a README of at most 200 lines. Its self-test plants each defect
# in a scratch repository and fails unless the check finds it.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Repository.Check COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_repository.py
           ${CMAKE_SOURCE_DIR})
  add_test(NAME Repository.CheckFindsPlantedDefects
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_repository.py --self-test)
  # Every scene in scenes/ rendered 16x16, 2 spp, in each integrator, bit for bit equal to the images
  # in tests/data/identical_images/ (scripts/check_identical_images.py; --update regenerates them
  # when a change is meant to change images). The sanitizer build compiles differently: not there.
  if(TARGET hydra-fourier AND NOT HF_SANITIZE)
    add_test(NAME Images.IdenticalToReferences
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_identical_images.py
                     --bin $<TARGET_FILE:hydra-fourier>)
  endif()
endif()
