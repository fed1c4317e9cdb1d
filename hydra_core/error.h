// Errors with a source location. Every user-facing problem (bad scene, bad parameter, missing file)
// is reported as "file:line: what is wrong" and the program exits non-zero without writing output.
#pragma once
#include <stdexcept>
#include <string>

namespace hf {

struct SourceLoc {
  std::string file;  // path as the user gave it (or resolved)
  int line = 0;      // 1-based; 0 = unknown
  std::string str() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
};

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void fail(const SourceLoc& loc, const std::string& msg) {
  throw Error(loc.file.empty() ? msg : loc.str() + ": " + msg);
}
[[noreturn]] inline void fail(const std::string& msg) { throw Error(msg); }

// Joins names for "valid choices are: a, b, c" messages.
template <class Container>
std::string joinNames(const Container& names) {
  std::string s;
  for (const auto& n : names) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

}  // namespace hf
