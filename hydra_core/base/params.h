// Typed parameters with defaults and strict checking (Mitsuba-style).
// A ParamSet holds name -> textual value, each with the place it was written (scene file:line, or
// "command line"). Plugins read what they understand through typed getters; after construction the
// owner calls checkUnused(), which fails on any parameter nobody read and lists the valid names.
#pragma once
#include <map>
#include <set>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"

namespace hf {

class ParamSet {
 public:
  void set(const std::string& name, const std::string& value, const SourceLoc& loc);
  bool has(const std::string& name) const { return values_.count(name) != 0; }

  int getInt(const std::string& name, int def) const;
  float getFloat(const std::string& name, float def) const;
  bool getBool(const std::string& name, bool def) const;
  std::string getString(const std::string& name, const std::string& def) const;
  // Value must be one of choices; the error lists them.
  std::string getEnum(const std::string& name, const std::vector<std::string>& choices,
                      const std::string& def) const;

  // Where a parameter was set (for error messages); empty loc if unset.
  SourceLoc where(const std::string& name) const;
  // Fails (file:line) on the first parameter that no getter asked for, naming the context
  // (e.g. "integrator 'fourier'") and the names that were asked for.
  void checkUnused(const std::string& context) const;
  std::vector<std::string> names() const;
  // The names every getter has been asked for so far, set or not: after a plugin is built from
  // this set, the parameters it reads (the list checkUnused names as valid).
  const std::set<std::string>& queried() const { return queried_; }

 private:
  struct Entry {
    std::string value;
    SourceLoc loc;
  };
  const Entry* lookup(const std::string& name) const;
  std::map<std::string, Entry> values_;
  mutable std::set<std::string> queried_;
};

}  // namespace hf
