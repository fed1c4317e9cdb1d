// A MaterialInput built in code (no XML) for the material tests. Parameters are set by path:
//   FakeMaterialInput in("name");
//   in.set("alpha", 0.3f); in.set("reflectance", Vec3(0.2f, 0.5f, 0.8f));
//   in.setSpectral("eta", SpectralParam::constant(0.2f)); in.setAttr("bsdf", "type", "ggx");
// has() is true for a path that was set and for every ancestor of one ("reflectivity" when
// "reflectivity/color" was set). finishUnused() lists what no getter read, like the XML loader.
#pragma once
#include <map>
#include <set>
#include <string>
#include <vector>

#include "hydra_core/base/diagnostics.h"
#include "hydra_core/shading/material.h"

namespace hf::test {

class FakeMaterialInput : public MaterialInput {
 public:
  explicit FakeMaterialInput(std::string name = "test_material", int id = 0) : name_(std::move(name)), id_(id) {}

  FakeMaterialInput& set(const std::string& path, float v) { values_[path] = {v}; return *this; }
  FakeMaterialInput& set(const std::string& path, const Vec3& v) { values_[path] = {v.x, v.y, v.z}; return *this; }
  FakeMaterialInput& setSpectral(const std::string& path, const SpectralParam& p) {
    spectral_.insert_or_assign(path, p);
    return *this;
  }
  FakeMaterialInput& setAttr(const std::string& path, const std::string& attr, const std::string& v) {
    attrs_[path + "@" + attr] = v;
    elements_.insert(path);
    return *this;
  }
  FakeMaterialInput& addElement(const std::string& path) { elements_.insert(path); return *this; }
  // <path><texture/></path>: what getTexture(path) returns.
  FakeMaterialInput& setTexture(const std::string& path, const TextureRef& t) {
    textures_[path] = t;
    elements_.insert(path);
    return *this;
  }
  FakeMaterialInput& setMaterial(const std::string& path, const Material* m) { materials_[path] = m; return *this; }

  int id() const override { return id_; }
  const std::string& name() const override { return name_; }
  SourceLoc loc() const override { return SourceLoc{"fake.xml", 1}; }
  SourceLoc loc(const std::string& path) const override { return SourceLoc{"fake.xml:" + path, 2}; }
  bool has(const std::string& path) const override {
    for (const auto& p : allPaths())
      if (p == path || (p.size() > path.size() && p.compare(0, path.size(), path) == 0 && p[path.size()] == '/'))
        return true;
    return false;
  }
  float getFloat(const std::string& path, float def) override {
    used_.insert(path);
    auto it = values_.find(path);
    return it == values_.end() ? def : it->second[0];
  }
  Vec3 getVec3(const std::string& path, const Vec3& def) override {
    used_.insert(path);
    auto it = values_.find(path);
    if (it == values_.end()) return def;
    const auto& v = it->second;
    return v.size() == 3 ? Vec3(v[0], v[1], v[2]) : Vec3(v[0]);
  }
  std::string getAttr(const std::string& path, const std::string& attr, const std::string& def) override {
    std::string key = path + "@" + attr;
    used_.insert(key);
    auto it = attrs_.find(key);
    return it == attrs_.end() ? def : it->second;
  }
  SpectralParam getSpectral(const std::string& path, const SpectralParam& def, RGBUsage usage) override {
    used_.insert(path);
    auto s = spectral_.find(path);
    if (s != spectral_.end()) return s->second;
    auto it = values_.find(path);
    if (it == values_.end()) return def;
    const auto& v = it->second;
    if (v.size() == 3) return SpectralParam::rgb(Vec3(v[0], v[1], v[2]), usage);
    return SpectralParam::constant(v[0]);
  }
  bool getTexture(const std::string& path, TextureRef& out, float) override {
    used_.insert(path + "/texture");
    auto it = textures_.find(path);
    if (it == textures_.end()) return false;
    out = it->second;
    return true;
  }
  const Material* getMaterialAttr(const std::string& path, const std::string& attr) override {
    used_.insert(path + "@" + attr);
    auto it = materials_.find(path + "@" + attr);
    return it == materials_.end() ? nullptr : it->second;
  }
  const Material* getMaterial(const std::string& path) override {
    used_.insert(path);
    auto it = materials_.find(path);
    return it == materials_.end() ? nullptr : it->second;
  }
  // Recorded, not printed: tests inspect warnings().
  void unsupported(const std::string& path, const std::string& kind, const std::string& what) override {
    warnings_.push_back(Warning{loc(path), kind, what});
  }
  const std::vector<Warning>& warnings() const { return warnings_; }

  // Paths / attributes set but never read.
  std::vector<std::string> unused() const {
    std::vector<std::string> r;
    for (const auto& kv : values_) if (!used_.count(kv.first)) r.push_back(kv.first);
    for (const auto& kv : spectral_) if (!used_.count(kv.first)) r.push_back(kv.first);
    for (const auto& kv : attrs_) if (!used_.count(kv.first)) r.push_back(kv.first);
    return r;
  }

 private:
  std::vector<std::string> allPaths() const {
    std::vector<std::string> r(elements_.begin(), elements_.end());
    for (const auto& kv : values_) r.push_back(kv.first);
    for (const auto& kv : spectral_) r.push_back(kv.first);
    for (const auto& kv : materials_) r.push_back(kv.first);
    return r;
  }
  std::string name_;
  int id_;
  std::vector<Warning> warnings_;
  std::map<std::string, std::vector<float>> values_;
  std::map<std::string, SpectralParam> spectral_;
  std::map<std::string, std::string> attrs_;
  std::map<std::string, const Material*> materials_;
  std::map<std::string, TextureRef> textures_;
  std::set<std::string> elements_;
  std::set<std::string> used_;
};

}  // namespace hf::test
