#include "hydra_core/base/number_format.h"

#include <cstdio>

namespace hf {

std::string formatFloat(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", double(v));
  return b;
}

std::string formatFloats(const float* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    if (i) s += ' ';
    s += formatFloat(v[i]);
  }
  return s;
}

}  // namespace hf
