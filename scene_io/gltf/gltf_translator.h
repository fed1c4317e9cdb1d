// The glTF translator's internals (scene_io/gltf/gltf_loader.h is its interface): the Gltf state
// that turns a tinygltf model into a SceneDescription, and the small helpers its parts share.
//   gltf_accessors.cpp   accessors, bufferViews and indices, validated before a byte is read
//   gltf_materials.cpp   textures and materials (the `gltf` material element)
//   gltf_meshes.cpp      primitives -> meshes
//   gltf_nodes.cpp       the node tree, cameras, punctual and emissive lights, the whole run
//   gltf_properties.cpp  every JSON property accounted for (unknown names are warnings)
#pragma once
#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "hydra_core/base/error.h"
#include "hydra_core/base/math.h"
#include "scene_io/gltf/gltf_loader.h"
#include "scene_io/scene_description.h"

namespace hf::gltf_detail {

namespace fs = std::filesystem;

// Extensions whose content is read (or that need nothing: mesh quantization is general accessor
// decoding here).
inline const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual",       "KHR_materials_emissive_strength", "KHR_materials_ior",
    "KHR_materials_transmission", "KHR_texture_transform",          "KHR_mesh_quantization"};

inline std::string quote(const std::string& s) { return s.empty() ? std::string() : " '" + s + "'"; }

inline int componentSize(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}
inline int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}
inline const char* typeName(int n) {
  switch (n) {
    case 1: return "SCALAR";
    case 2: return "VEC2";
    case 3: return "VEC3";
    case 4: return "VEC4";
    default: return "?";
  }
}

// Files tinygltf reads (the .gltf/.glb itself, external buffers and images): regular files only.
// tinygltf's own reader opens a folder, a device (/dev/zero) or a FIFO like a file and sizes its
// buffer from tellg(), i.e. an absurd allocation or a read that never ends.
inline bool readRegularFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::is_directory(st)) {
    if (err) *err += "'" + path + "' is a folder, not a file\n";
    return false;
  }
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    if (err) *err += "'" + path + "' is not a regular file\n";
    return false;
  }
  return tinygltf::ReadWholeFile(out, err, path, user);
}

// Image bytes are kept encoded; OpenImageIO decodes them (TextureSource). For an image in a
// bufferView, tinygltf hands over &buffer.data[byteOffset] and byteLength without checking them
// against the buffer: they are checked here (user = the model being loaded, whose buffers and
// bufferViews are already parsed) before a byte is read.
inline bool keepImageBytes(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                    const unsigned char* bytes, int size, void* user) {
  const auto* model = static_cast<const tinygltf::Model*>(user);
  if (image->bufferView >= 0 && model) {
    const tinygltf::BufferView& v = model->bufferViews[size_t(image->bufferView)];  // index checked by tinygltf
    const tinygltf::Buffer& b = model->buffers[size_t(v.buffer)];                   // likewise
    if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset) {
      if (err)
        *err += "image " + std::to_string(index) + ": bufferView " + std::to_string(image->bufferView) + " (byteOffset " +
                std::to_string(v.byteOffset) + ", byteLength " + std::to_string(v.byteLength) + ") exceeds buffer " +
                std::to_string(v.buffer) + " of " + std::to_string(b.data.size()) + " bytes\n";
      return false;
    }
  }
  if (size < 0) {
    if (err) *err += "image " + std::to_string(index) + ": negative byte length\n";
    return false;
  }
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}


struct Gltf {
  std::string path;
  GltfOptions opt;
  tinygltf::Model model;
  SceneDescription d;

  // (mesh, primitive) -> description mesh index (-1 = skipped: no triangles)
  std::map<std::pair<int, int>, int> primMesh;
  std::map<int, int> materialId;  // glTF material index (-1 = default) -> material id
  std::set<int> emissiveMaterials;  // material ids that emit
  std::vector<int> imageTexture;  // glTF image -> textures index (-1 = not yet)
  struct CameraPlacement {
    int camera, node;
    Mat4d world;
  };
  std::vector<CameraPlacement> cameras;
  struct LightPlacement {
    int light, node;
    Mat4d world;
  };
  std::vector<LightPlacement> lights;
  std::set<std::string> warned;

  [[noreturn]] void error(const std::string& msg) const { fail(SourceLoc{path, 0}, msg); }
  // A recognised feature that is not implemented (diagnostics.h): a warning, an error with strict.
  void warn(const std::string& msg) {
    if (opt.strict) fail(SourceLoc{path, 0}, msg + " (an error under --strict)");
    if (warned.insert(msg).second) d.warnings.push_back(Warning{SourceLoc{path, 0}, "gltf: " + msg, msg});
  }
  // The same with a kind of its own, so that repeats of one kind are summarised together.
  void warn(const std::string& kind, const std::string& msg) {
    if (opt.strict) fail(SourceLoc{path, 0}, msg + " (an error under --strict)");
    if (warned.insert(msg).second) d.warnings.push_back(Warning{SourceLoc{path, 0}, kind, msg});
  }
  void note(const std::string& msg) {
    if (warned.insert(msg).second) d.notes.push_back(path + ": note: " + msg);
  }

  // ------------------------------------------------------------------------------------------
  // Accessors

  std::string accName(int a, const std::string& what) const;

  // Checks that `count` elements of `elemSize` bytes at `offset` with `stride` lie in bufferView bv;
  // returns a pointer to the first element.
  const unsigned char* viewData(int bv, size_t offset, size_t count, size_t elemSize, size_t stride,
                                const std::string& who) const;

  static double decode(const unsigned char* p, int ct, bool normalized);

  // Reads accessor a as `ncomp` components per element (ncomp must match its type), decoding
  // (normalised) integers; sparse substitution applied.
  std::vector<double> readAccessor(int a, int ncomp, const std::string& what, size_t* countOut = nullptr) const;

  // Byte offset of element i of accessor a inside its buffer (for messages).
  std::string byteOffsetOf(int a, size_t i) const;

  std::vector<uint32_t> readIndices(int a, size_t vertexCount, const std::string& what) const;

  // ------------------------------------------------------------------------------------------
  // Textures

  // The textures index of glTF texture `tex` (its image), or -1 if the texture has no usable image.
  int textureSource(int tex, const std::string& who);

  // Adds <texture id type="texref" input_gamma matrix addressing_mode_u/v/> to node for a glTF
  // textureInfo (index, texCoord, extensions); returns false if the texture is unusable.
  bool addTexture(ParamNode& node, int texIndex, const tinygltf::ExtensionMap& ext, const std::string& gamma,
                  const std::string& who, int* texCoord);

  // ------------------------------------------------------------------------------------------
  // Materials

  struct MatInfo {
    int uvSet = 0;         // the TEXCOORD_n its textures use
    bool normalMap = false;
    bool emissive = false;
  };
  std::map<int, MatInfo> matInfo;  // by material id

  static double extNumber(const tinygltf::ExtensionMap& ext, const char* e, const char* k, double def);

  int material(int gi);
  std::map<int, ParamNode> emissionNodes;  // material id -> area light element

  // ------------------------------------------------------------------------------------------
  // Meshes

  int primitiveMesh(int mi, int pi);

  // ------------------------------------------------------------------------------------------
  // Nodes

  Mat4d localMatrix(const tinygltf::Node& n, int ni) const;

  void visit(int ni, const Mat4d& parent, std::vector<int>& stack);

  static std::string gnum(double v);

  void punctualLight(const LightPlacement& p);

  void chooseCamera();

  // No camera in the file: look at the bounds' centre from +Z (glTF's front), slightly above,
  // at a distance that fits the bounding sphere into the 45-degree field of view.
  void frameBounds();

  // The extensionsRequired of the file's JSON (a .gltf, or the JSON chunk of a .glb), read without
  // tinygltf: a file that needs an extension this loader lacks (Draco, meshopt) usually fails
  // tinygltf's own checks first (accessors without a bufferView), and the message must name the
  // extension. Empty when the JSON cannot be read.
  // The file's JSON (a .glb's JSON chunk); "" when it cannot be read.
  std::string jsonText() const;
  std::vector<std::string> requiredExtensions() const;
  [[noreturn]] void unsupportedRequired(const std::vector<std::string>& names) const;

  void run();
};

// Properties of the JSON that the glTF 2.0 specification does not define, outside extension
// objects and extras: (kind, message) pairs, the message naming the nearest known property
// (gltf_properties.cpp).
std::vector<std::pair<std::string, std::string>> unknownGltfProperties(const std::string& jsonText);

}  // namespace hf::gltf_detail
