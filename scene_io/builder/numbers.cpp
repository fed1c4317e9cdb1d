// Numbers in scene documents: Hydra XML's syntax (strtod then float, integers that may be written as integral floats).
#include "scene_io/builder/builder.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <unistd.h>

namespace hf::scene_builder {

std::vector<std::string> splitWs(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

float toFloat(const std::string& w, const SourceLoc& loc, const std::string& what) {
  const char* c = w.c_str();
  char* end = nullptr;
  errno = 0;
  double d = std::strtod(c, &end);
  if (end == c || *end != '\0') fail(loc, "bad number '" + w + "' in " + what);
  if (!std::isfinite(d)) fail(loc, "non-finite number '" + w + "' in " + what);
  if (std::abs(d) > double(std::numeric_limits<float>::max()))
    fail(loc, "number '" + w + "' in " + what + " is out of the float range");
  return float(d);  // tiny values underflow to denormals or 0, which is fine
}

std::vector<float> toFloats(const std::string& s, const SourceLoc& loc, const std::string& what) {
  std::vector<float> v;
  for (const auto& w : splitWs(s)) v.push_back(toFloat(w, loc, what));
  return v;
}

long toInt(const std::string& s0, const SourceLoc& loc, const std::string& what) {
  std::string s = s0;
  s.erase(0, s.find_first_not_of(" \t\r\n"));
  s.erase(s.find_last_not_of(" \t\r\n") + 1);
  const char* c = s.c_str();
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(c, &end, 10);
  if (end == c || *end != '\0' || errno == ERANGE) {
    // Accept integral floats ("2.0", "1e3") as some exporters write them.
    double d = std::strtod(c, &end);
    if (end != c && *end == '\0' && std::isfinite(d) && d == std::floor(d) && std::abs(d) < 2e9) return long(d);
    fail(loc, "bad integer '" + s0 + "' in " + what);
  }
  if (v > std::numeric_limits<int>::max() || v < std::numeric_limits<int>::min())
    fail(loc, "integer '" + s0 + "' in " + what + " is out of range");
  return v;
}

bool isBlank(const char* s) {
  for (; *s; ++s)
    if (!std::isspace(static_cast<unsigned char>(*s))) return false;
  return true;
}

}  // namespace hf::scene_builder
