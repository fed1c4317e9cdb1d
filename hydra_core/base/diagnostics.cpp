#include "hydra_core/base/diagnostics.h"

#include <map>

namespace hf {

std::string Warning::str() const {
  return (loc.file.empty() ? std::string() : loc.str() + ": ") + "warning: " + message;
}

void Diagnostics::unsupported(const SourceLoc& loc, const std::string& kind, const std::string& message) {
  if (strict_) fail(loc, message + " (an error under --strict)");
  warnings_.push_back(Warning{loc, kind, message});
}

std::vector<std::string> summarizeWarnings(const std::vector<Warning>& warnings) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Warning*>> byKind;
  for (const Warning& w : warnings) {
    auto& v = byKind[w.kind];
    if (v.empty()) order.push_back(w.kind);
    v.push_back(&w);
  }
  std::vector<std::string> lines;
  for (const std::string& kind : order) {
    const auto& v = byKind[kind];
    std::string line = v.front()->str();
    if (v.size() > 1) {
      line += " (and " + std::to_string(v.size() - 1) + " more like it";
      constexpr size_t kShown = 3;
      for (size_t i = 1; i < v.size() && i <= kShown; ++i) {
        line += i == 1 ? ": " : ", ";
        line += v[i]->loc.str();
      }
      if (v.size() - 1 > kShown) line += ", ...";
      line += ")";
    }
    lines.push_back(line);
  }
  return lines;
}

}  // namespace hf
