// Numbers in scene documents, with the builder's messages; the parsing is hydra_core/base/number_text.h's.
#include "scene_io/builder/builder.h"

#include "hydra_core/base/number_text.h"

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
  float v = 0;
  switch (parseFloatText(w, v)) {
    case NumberText::Ok: return v;  // tiny values underflow to denormals or 0, which is fine
    case NumberText::NonFinite: fail(loc, "non-finite number '" + w + "' in " + what);
    case NumberText::OutOfRange: fail(loc, "number '" + w + "' in " + what + " is out of the float range");
    default: fail(loc, "bad number '" + w + "' in " + what);
  }
}

std::vector<float> toFloats(const std::string& s, const SourceLoc& loc, const std::string& what) {
  std::vector<float> v;
  for (const auto& w : splitWs(s)) v.push_back(toFloat(w, loc, what));
  return v;
}

long toInt(const std::string& s, const SourceLoc& loc, const std::string& what) {
  long v = 0;
  switch (parseIntText(s, v)) {
    case NumberText::Ok: return v;
    case NumberText::OutOfRange: fail(loc, "integer '" + s + "' in " + what + " is out of range");
    default: fail(loc, "bad integer '" + s + "' in " + what);
  }
}

bool isBlank(const char* s) {
  for (; *s; ++s)
    if (!std::isspace(static_cast<unsigned char>(*s))) return false;
  return true;
}

}  // namespace hf::scene_builder
