// Located warnings for what a scene asks for that is recognised but not implemented (a feature of
// the Hydra format, a glTF extension): each warning says what is done instead. Broken input is
// never a warning: it stays an hf::Error (fail()). Under --strict (LoadOptions::strict) every
// warning is an error with the same text.
//
//   diag.unsupported(loc, "hydra_material/translucency",
//                    "translucency is not implemented; the material is rendered without it");
//
// Repeats of one kind are summarised once (first location, count), listed at the end of loading.
#pragma once
#include <string>
#include <vector>

#include "hydra_core/base/error.h"

namespace hf {

struct Warning {
  SourceLoc loc;
  std::string kind;     // groups repeats: "texture type=proc", "hydra_material/opacity", ...
  std::string message;  // what is not implemented and what is done instead
  std::string str() const;  // "file:line: warning: message"
};

class Diagnostics {
 public:
  explicit Diagnostics(bool strict = false) : strict_(strict) {}
  bool strict() const { return strict_; }
  // Records a warning; with strict, throws hf::Error "file:line: message (an error under --strict)".
  void unsupported(const SourceLoc& loc, const std::string& kind, const std::string& message);
  const std::vector<Warning>& warnings() const { return warnings_; }

 private:
  bool strict_;
  std::vector<Warning> warnings_;
};

// One line per kind, in the order the kinds first appeared: the first occurrence's
// "file:line: warning: message", plus " (and N more like it: file:line, ...)" for repeats.
std::vector<std::string> summarizeWarnings(const std::vector<Warning>& warnings);

}  // namespace hf
