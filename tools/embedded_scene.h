// The default demo scene (scenes/cornell/: XML, meshes, spectra) compiled into the executable, so that
// `hydra-fourier` with no argument renders without the source tree. Files are served through the
// loader's virtual file system (LoadOptions::readFile) under the prefix "<embedded>/":
//   <embedded>/cornell/cornell.xml, <embedded>/cornell/meshes/room.vsgf, ...
// The list of files is made at configure time by tools/CMakeLists.txt (every file below
// scenes/cornell/), the bytes are .incbin'ed by a generated assembly file.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace hf::embedded {

inline constexpr const char* kPrefix = "<embedded>/";
inline constexpr const char* kDefaultScene = "<embedded>/cornell/cornell.xml";

// True if path names the embedded file system (starts with "<embedded>/").
bool isEmbeddedPath(const std::string& path);
// The bytes of an embedded file; the path is normalised first ("a/./b", "a/x/../b", "a//b");
// nullopt if there is no such file.
std::optional<std::string> read(const std::string& path);
// Every embedded file, with its "<embedded>/..." path.
std::vector<std::string> list();

}  // namespace hf::embedded
