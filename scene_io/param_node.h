// The located parameter tree of a scene description: every element of a scene (a library entry, a
// material or light with its parameters, a camera, render settings) as a node with its name,
// attributes in the order written, child elements, character data and the line it was written on.
// Hydra XML is parsed into it (scene_io/hydra/hydra_loader.cpp) and glTF is translated into it
// (scene_io/gltf/), so that one reader (the scene builder's typed getters) reads both, with one set
// of messages. Values follow Hydra XML: the attribute "val" as in <color val="0.5 0.5 0.5"/>, or the
// character data as in <fov>45</fov>; texture references are <texture id=... type="texref" .../>.
//
// ParamNodeView is a read-only view with the navigation the builder needs (siblings, parent): it is
// valid once linkParents() has been called on the finished tree, which must not change afterwards.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "hydra_core/base/math.h"

namespace hf {

struct ParamNode {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attrs;
  std::vector<ParamNode> children;
  std::string text;                   // character data (<fov>45</fov>), "" when none
  int line = 0;                       // line in the source file; 0 = made in memory
  const ParamNode* parent = nullptr;  // set by linkParents()

  ParamNode() = default;
  explicit ParamNode(std::string n) : name(std::move(n)) {}
  ParamNode& add(const std::string& childName);                        // appends a child, returns it
  ParamNode& set(const std::string& attr, const std::string& value);   // sets (or replaces) an attribute
  ParamNode& setVal(float v);                                          // val="v"
  ParamNode& setVal(const Vec3& v);                                    // val="x y z"
  const std::string* attr(const std::string& a) const;
  const ParamNode* child(const std::string& n) const;
  const ParamNode* find(const std::string& path) const;  // "a/b"; "" = this
};

// Sets every node's parent pointer below `root` (root's own is left as it is).
void linkParents(ParamNode& root);

class ParamAttrView {
 public:
  ParamAttrView() = default;
  explicit ParamAttrView(const std::pair<std::string, std::string>* a) : a_(a) {}
  explicit operator bool() const { return a_ != nullptr; }
  const char* name() const { return a_ ? a_->first.c_str() : ""; }
  const char* value() const { return a_ ? a_->second.c_str() : ""; }
  // The value, or `def` when the attribute is absent.
  const char* as_string(const char* def = "") const { return a_ ? a_->second.c_str() : def; }

 private:
  const std::pair<std::string, std::string>* a_ = nullptr;
};

class ParamNodeView {
 public:
  ParamNodeView() = default;
  ParamNodeView(const ParamNode* n) : n_(n) {}  // NOLINT: a view of a node
  explicit operator bool() const { return n_ != nullptr; }
  bool operator==(const ParamNodeView& o) const { return n_ == o.n_; }
  bool operator!=(const ParamNodeView& o) const { return n_ != o.n_; }
  const ParamNode* node() const { return n_; }
  const void* key() const { return n_; }  // identity, for sets of visited nodes
  const char* name() const { return n_ ? n_->name.c_str() : ""; }
  int line() const { return n_ ? n_->line : 0; }
  const char* text() const { return n_ ? n_->text.c_str() : ""; }

  ParamAttrView attribute(const std::string& a) const {
    if (n_)
      for (const auto& kv : n_->attrs)
        if (kv.first == a) return ParamAttrView(&kv);
    return {};
  }
  std::vector<ParamAttrView> attributes() const {
    std::vector<ParamAttrView> r;
    if (n_)
      for (const auto& kv : n_->attrs) r.emplace_back(&kv);
    return r;
  }
  ParamNodeView child(const std::string& nm) const { return n_ ? n_->child(nm) : nullptr; }
  std::vector<ParamNodeView> children() const {
    std::vector<ParamNodeView> r;
    if (n_)
      for (const auto& c : n_->children) r.emplace_back(&c);
    return r;
  }
  std::vector<ParamNodeView> children(const std::string& nm) const {
    std::vector<ParamNodeView> r;
    if (n_)
      for (const auto& c : n_->children)
        if (c.name == nm) r.emplace_back(&c);
    return r;
  }
  ParamNodeView find(const std::string& path) const { return n_ ? n_->find(path) : nullptr; }  // "a/b"
  ParamNodeView parent() const { return n_ ? n_->parent : nullptr; }
  // The k-th (0-based) child called nm, or none.
  ParamNodeView child(const std::string& nm, int k) const {
    if (n_)
      for (const auto& c : n_->children)
        if (c.name == nm && k-- == 0) return &c;
    return nullptr;
  }

 private:
  const ParamNode* n_ = nullptr;
};

}  // namespace hf
