#include "hydra_core/base/params.h"

#include "hydra_core/base/number_text.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>

namespace hf {

void ParamSet::set(const std::string& name, const std::string& value, const SourceLoc& loc) {
  values_[name] = Entry{value, loc};
}

const ParamSet::Entry* ParamSet::lookup(const std::string& name) const {
  queried_.insert(name);
  auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

int ParamSet::getInt(const std::string& name, int def) const {
  const Entry* e = lookup(name);
  if (!e) return def;
  long v = 0;
  if (parseIntText(e->value, v) != NumberText::Ok)
    fail(e->loc, "parameter '" + name + "' must be an integer, got '" + e->value + "'");
  return int(v);
}

float ParamSet::getFloat(const std::string& name, float def) const {
  const Entry* e = lookup(name);
  if (!e) return def;
  float v = 0;
  if (parseFloatText(e->value, v) != NumberText::Ok)
    fail(e->loc, "parameter '" + name + "' must be a finite number, got '" + e->value + "'");
  return v;
}

bool ParamSet::getBool(const std::string& name, bool def) const {
  const Entry* e = lookup(name);
  if (!e) return def;
  bool v = def;
  if (!parseBoolText(e->value, v))
    fail(e->loc, "parameter '" + name + "' must be a boolean (true/false/1/0), got '" + e->value + "'");
  return v;
}

std::string ParamSet::getString(const std::string& name, const std::string& def) const {
  const Entry* e = lookup(name);
  return e ? e->value : def;
}

std::string ParamSet::getEnum(const std::string& name, const std::vector<std::string>& choices,
                              const std::string& def) const {
  const Entry* e = lookup(name);
  if (!e) return def;
  for (const auto& c : choices)
    if (c == e->value) return c;
  fail(e->loc, "parameter '" + name + "' has invalid value '" + e->value +
                   "'; valid choices are: " + joinNames(choices));
}

SourceLoc ParamSet::where(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? SourceLoc{} : it->second.loc;
}

void ParamSet::checkUnused(const std::string& context) const {
  for (const auto& [name, e] : values_) {
    if (!queried_.count(name))
      fail(e.loc, "unknown parameter '" + name + "' for " + context +
                      "; valid parameters are: " + (queried_.empty() ? std::string("(none)") : joinNames(queried_)));
  }
}

std::vector<std::string> ParamSet::names() const {
  std::vector<std::string> n;
  for (const auto& kv : values_) n.push_back(kv.first);
  return n;
}

}  // namespace hf
