#include "hydra_core/base/number_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace hf {

namespace {

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r\n") + 1 - a);
}

}  // namespace

NumberText parseFloatText(const std::string& text, float& out) {
  const std::string s = trimmed(text);
  const char* c = s.c_str();
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(c, &end);
  if (s.empty() || end == c || *end != '\0') return NumberText::NotANumber;
  if (!std::isfinite(d)) return NumberText::NonFinite;
  if (std::abs(d) > double(std::numeric_limits<float>::max())) return NumberText::OutOfRange;
  out = float(d);
  return NumberText::Ok;
}

NumberText parseIntText(const std::string& text, long& out) {
  const std::string s = trimmed(text);
  const char* c = s.c_str();
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(c, &end, 10);
  if (s.empty() || end == c || *end != '\0' || errno == ERANGE) {
    const double d = std::strtod(c, &end);
    if (s.empty() || end == c || *end != '\0' || !std::isfinite(d) || d != std::floor(d)) return NumberText::NotANumber;
    if (std::abs(d) >= 2e9) return NumberText::OutOfRange;
    v = long(d);
  }
  if (v > std::numeric_limits<int>::max() || v < std::numeric_limits<int>::min()) return NumberText::OutOfRange;
  out = v;
  return NumberText::Ok;
}

bool parseBoolText(const std::string& text, bool& out) {
  const std::string v = trimmed(text);
  if (v == "1" || v == "true" || v == "on" || v == "yes") return out = true, true;
  if (v == "0" || v == "false" || v == "off" || v == "no") return out = false, true;
  return false;
}

}  // namespace hf
