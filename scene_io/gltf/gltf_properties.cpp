// Every property of a glTF file is accounted for: the JSON is walked against the property names of
// the glTF 2.0 specification, object by object. A name that is not one of them (a misspelt
// "baseColorFactr", a property of a later version) is a warning naming where it is and the nearest
// known name, an error under --strict: tinygltf skips such names silently, so that a typo would
// otherwise render with the default. Extension objects and "extras" are free-form and not walked.
#include "scene_io/gltf/gltf_translator.h"

#include <regex>

namespace hf::gltf_detail {

namespace {

using Names = std::vector<std::string>;
using json = nlohmann::json;

// The names every object may carry besides its own.
const Names kCommon = {"extensions", "extras"};

struct Walker {
  std::vector<std::pair<std::string, std::string>>* out;  // (kind, message)

  void check(const json& o, const std::string& where, const Names& own) {
    if (!o.is_object()) return;
    Names known = own;
    known.insert(known.end(), kCommon.begin(), kCommon.end());
    for (auto it = o.begin(); it != o.end(); ++it) {
      if (std::find(known.begin(), known.end(), it.key()) != known.end()) continue;
      const std::string near = nearestName(it.key(), known);
      // The kind groups repeats of one name in one kind of object (accessors[0], accessors[1], ...).
      const std::string kind = "gltf: unknown property '" + it.key() + "' in " + std::regex_replace(where, std::regex(R"(\[[0-9]+\])"), "[]");
      out->push_back({kind, "unknown property '" + it.key() + "' in " + where + " is not a glTF 2.0 property; it is ignored" +
                                 (near.empty() ? std::string() : " (did you mean '" + near + "'?)")});
    }
  }
  template <class F>
  void each(const json& root, const char* array, F&& f) {
    if (!root.is_object() || !root.contains(array) || !root[array].is_array()) return;
    const json& a = root[array];
    for (size_t i = 0; i < a.size(); ++i) f(a[i], std::string(array) + "[" + std::to_string(i) + "]");
  }
  void child(const json& o, const char* key, const std::string& where, const Names& own) {
    if (o.is_object() && o.contains(key)) check(o[key], where + "." + key, own);
  }
};

const Names kTextureInfo = {"index", "texCoord"};

}  // namespace

std::vector<std::pair<std::string, std::string>> unknownGltfProperties(const std::string& jsonText) {
  std::vector<std::pair<std::string, std::string>> out;
  const json j = json::parse(jsonText, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return out;  // tinygltf reports a malformed file
  Walker w{&out};
  w.check(j, "the glTF root", {"asset", "scene", "scenes", "nodes", "meshes", "accessors", "bufferViews", "buffers",
                               "materials", "textures", "images", "samplers", "cameras", "skins", "animations",
                               "extensionsUsed", "extensionsRequired"});
  if (j.contains("asset")) w.check(j["asset"], "asset", {"copyright", "generator", "version", "minVersion"});
  w.each(j, "scenes", [&](const json& o, const std::string& at) { w.check(o, at, {"nodes", "name"}); });
  w.each(j, "nodes", [&](const json& o, const std::string& at) {
    w.check(o, at, {"camera", "children", "skin", "matrix", "mesh", "rotation", "scale", "translation", "weights", "name"});
  });
  w.each(j, "meshes", [&](const json& m, const std::string& at) {
    w.check(m, at, {"primitives", "weights", "name"});
    w.each(m, "primitives", [&](const json& p, const std::string& pat) {
      w.check(p, at + "." + pat, {"attributes", "indices", "material", "mode", "targets"});
    });
  });
  w.each(j, "accessors", [&](const json& a, const std::string& at) {
    w.check(a, at, {"bufferView", "byteOffset", "componentType", "normalized", "count", "type", "max", "min", "sparse", "name"});
    if (a.is_object() && a.contains("sparse")) {
      const json& s = a["sparse"];
      w.check(s, at + ".sparse", {"count", "indices", "values"});
      w.child(s, "indices", at + ".sparse", {"bufferView", "byteOffset", "componentType"});
      w.child(s, "values", at + ".sparse", {"bufferView", "byteOffset"});
    }
  });
  w.each(j, "bufferViews", [&](const json& o, const std::string& at) {
    w.check(o, at, {"buffer", "byteOffset", "byteLength", "byteStride", "target", "name"});
  });
  w.each(j, "buffers", [&](const json& o, const std::string& at) { w.check(o, at, {"uri", "byteLength", "name"}); });
  w.each(j, "materials", [&](const json& m, const std::string& at) {
    w.check(m, at, {"name", "pbrMetallicRoughness", "normalTexture", "occlusionTexture", "emissiveTexture", "emissiveFactor",
                    "alphaMode", "alphaCutoff", "doubleSided"});
    if (m.is_object() && m.contains("pbrMetallicRoughness")) {
      const json& p = m["pbrMetallicRoughness"];
      const std::string pat = at + ".pbrMetallicRoughness";
      w.check(p, pat, {"baseColorFactor", "baseColorTexture", "metallicFactor", "roughnessFactor", "metallicRoughnessTexture"});
      w.child(p, "baseColorTexture", pat, kTextureInfo);
      w.child(p, "metallicRoughnessTexture", pat, kTextureInfo);
    }
    w.child(m, "normalTexture", at, {"index", "texCoord", "scale"});
    w.child(m, "occlusionTexture", at, {"index", "texCoord", "strength"});
    w.child(m, "emissiveTexture", at, kTextureInfo);
  });
  w.each(j, "textures", [&](const json& o, const std::string& at) { w.check(o, at, {"sampler", "source", "name"}); });
  w.each(j, "images", [&](const json& o, const std::string& at) { w.check(o, at, {"uri", "mimeType", "bufferView", "name"}); });
  w.each(j, "samplers", [&](const json& o, const std::string& at) {
    w.check(o, at, {"magFilter", "minFilter", "wrapS", "wrapT", "name"});
  });
  w.each(j, "cameras", [&](const json& c, const std::string& at) {
    w.check(c, at, {"orthographic", "perspective", "type", "name"});
    w.child(c, "perspective", at, {"aspectRatio", "yfov", "zfar", "znear"});
    w.child(c, "orthographic", at, {"xmag", "ymag", "zfar", "znear"});
  });
  w.each(j, "skins", [&](const json& o, const std::string& at) {
    w.check(o, at, {"inverseBindMatrices", "skeleton", "joints", "name"});
  });
  w.each(j, "animations", [&](const json& a, const std::string& at) {
    w.check(a, at, {"channels", "samplers", "name"});
    w.each(a, "channels", [&](const json& c, const std::string& cat) {
      w.check(c, at + "." + cat, {"sampler", "target"});
      w.child(c, "target", at + "." + cat, {"node", "path"});
    });
    w.each(a, "samplers", [&](const json& s, const std::string& sat) {
      w.check(s, at + "." + sat, {"input", "interpolation", "output"});
    });
  });
  return out;
}

}  // namespace hf::gltf_detail
