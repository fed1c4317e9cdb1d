// Plugin registry: a plugin registers itself by name in one line in its own file,
//   HF_REGISTER_INTEGRATOR(MyIntegrator, "my_name", "one-line description");
// and the core creates it by name without knowing the type. Registration runs during static
// initialisation; plugin code is built as CMake OBJECT libraries so the linker keeps it.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"

namespace hf {

template <class B, class... Args>
class Registry {
 public:
  using Base = B;
  using Factory = std::function<std::unique_ptr<Base>(Args...)>;
  struct Entry {
    Factory factory;
    std::string description;
  };

  static Registry& instance() {
    static Registry r;  // function-local: safe against static-initialisation order
    return r;
  }
  bool add(const std::string& name, Factory f, const std::string& description) {
    entries_[name] = Entry{std::move(f), description};
    return true;
  }
  bool has(const std::string& name) const { return entries_.count(name) != 0; }
  // kind: "integrator", "material", ... for the error message.
  std::unique_ptr<Base> create(const std::string& kind, const std::string& name, const SourceLoc& loc,
                               Args... args) const {
    auto it = entries_.find(name);
    if (it == entries_.end())
      fail(loc, "unknown " + kind + " '" + name + "'; valid choices are: " + joinNames(names()));
    return it->second.factory(std::forward<Args>(args)...);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& kv : entries_) n.push_back(kv.first);
    return n;
  }
  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::map<std::string, Entry> entries_;
};

#define HF_CONCAT_IMPL(a, b) a##b
#define HF_CONCAT(a, b) HF_CONCAT_IMPL(a, b)
// Generic one-line registration: REGISTRY is a Registry<...> type, CLASS is constructed from the
// registry's Args.
#define HF_REGISTER(REGISTRY, CLASS, NAME, DESC)                                                   \
  static const bool HF_CONCAT(hf_registered_, __LINE__) = REGISTRY::instance().add(                \
      NAME, [](auto&&... a) -> std::unique_ptr<typename REGISTRY::Base> {                          \
        return std::make_unique<CLASS>(std::forward<decltype(a)>(a)...);                           \
      },                                                                                           \
      DESC)

}  // namespace hf
