# System packages only (Debian 12). scripts/setup.sh installs them.
# Imported targets visible to every directory (TBB::tbb, GTest::gtest_main, ... are used outside external/).
set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(pugixml REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyGLTF REQUIRED)  # Debian's libtinygltf-dev: tiny_gltf.h + libtinygltf.so (stb, nlohmann-json inside)

add_library(hf_external INTERFACE)
target_link_libraries(hf_external INTERFACE embree TBB::tbb OpenImageIO::OpenImageIO pugixml::pugixml Threads::Threads
  TinyGLTF::TinyGLTF)

if(HF_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(HF_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
