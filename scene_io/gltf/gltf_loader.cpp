// glTF 2.0 -> SceneDescription -> Scene. See gltf_loader.h and docs/gltf.md.
//
// Structure: tinygltf parses the JSON/GLB and reads buffers and image bytes (images are kept
// encoded, "as is", and decoded later by OpenImageIO exactly as the Hydra loader decodes texture
// files). Everything this file reads from the model is validated here first (indices into every
// array, accessor/bufferView/buffer extents, strides, index values, finite positions), so that a
// malformed file is a located error, never a crash. Then: the scene's node tree is walked (TRS or
// matrix, column-major in glTF, row-major Mat4 here), each (mesh, primitive) becomes one Mesh (built
// once, instanced by every node that uses it), each material a `gltf` material element, each
// KHR_lights_punctual light and each emissive primitive instance a light element, the chosen camera
// the Camera.
#include "gltf_loader.h"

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

namespace hf {

namespace fs = std::filesystem;

bool isGltfPath(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".gltf" || ext == ".glb";
}

namespace {

// Extensions whose content is read (or that need nothing: mesh quantization is general accessor
// decoding here).
const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual",       "KHR_materials_emissive_strength", "KHR_materials_ior",
    "KHR_materials_transmission", "KHR_texture_transform",          "KHR_mesh_quantization"};

std::string quote(const std::string& s) { return s.empty() ? std::string() : " '" + s + "'"; }

int componentSize(int ct) {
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
int componentCount(int type) {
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
const char* typeName(int n) {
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
bool readRegularFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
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
bool keepImageBytes(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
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

struct Mat4d {
  double m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  // row-major
  Mat4d operator*(const Mat4d& o) const {
    Mat4d r;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        double s = 0;
        for (int k = 0; k < 4; ++k) s += m[i * 4 + k] * o.m[k * 4 + j];
        r.m[i * 4 + j] = s;
      }
    return r;
  }
  Mat4 toFloat() const {
    Mat4 f;
    for (int i = 0; i < 16; ++i) f.m[i] = float(m[i]);
    return f;
  }
};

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
  void note(const std::string& msg) {
    if (warned.insert(msg).second) d.notes.push_back(path + ": note: " + msg);
  }

  // ------------------------------------------------------------------------------------------
  // Accessors

  std::string accName(int a, const std::string& what) const {
    return "accessor " + std::to_string(a) + quote(a >= 0 && size_t(a) < model.accessors.size() ? model.accessors[a].name : "") +
           " (" + what + ")";
  }

  // Checks that `count` elements of `elemSize` bytes at `offset` with `stride` lie in bufferView bv;
  // returns a pointer to the first element.
  const unsigned char* viewData(int bv, size_t offset, size_t count, size_t elemSize, size_t stride,
                                const std::string& who) const {
    if (bv < 0 || size_t(bv) >= model.bufferViews.size())
      error(who + ": bufferView " + std::to_string(bv) + " does not exist (the file has " +
            std::to_string(model.bufferViews.size()) + ")");
    const tinygltf::BufferView& v = model.bufferViews[bv];
    if (v.buffer < 0 || size_t(v.buffer) >= model.buffers.size())
      error(who + ": bufferView " + std::to_string(bv) + " refers to buffer " + std::to_string(v.buffer) +
            ", which does not exist (the file has " + std::to_string(model.buffers.size()) + ")");
    const tinygltf::Buffer& b = model.buffers[v.buffer];
    if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset)
      error(who + ": bufferView " + std::to_string(bv) + " (byteOffset " + std::to_string(v.byteOffset) +
            ", byteLength " + std::to_string(v.byteLength) + ") exceeds buffer " + std::to_string(v.buffer) + quote(b.uri.rfind("data:", 0) == 0 ? "" : b.uri) +
            " of " + std::to_string(b.data.size()) + " bytes" + (b.data.empty() ? " (missing or empty)" : ""));
    if (count == 0) return b.data.data() + v.byteOffset;
    const size_t need = offset + stride * (count - 1) + elemSize;
    if (offset > v.byteLength || need > v.byteLength || need < offset)
      error(who + ": " + std::to_string(count) + " elements of " + std::to_string(elemSize) + " bytes (stride " +
            std::to_string(stride) + ") from byte offset " + std::to_string(offset) + " need " + std::to_string(need) +
            " bytes, bufferView " + std::to_string(bv) + " has " + std::to_string(v.byteLength));
    return b.data.data() + v.byteOffset + offset;
  }

  static double decode(const unsigned char* p, int ct, bool normalized) {
    switch (ct) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
      case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
      case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return normalized ? v / 4294967295.0 : v; }
      case TINYGLTF_COMPONENT_TYPE_INT: { int32_t v; std::memcpy(&v, p, 4); return v; }
    }
    return 0;
  }

  // Reads accessor a as `ncomp` components per element (ncomp must match its type), decoding
  // (normalised) integers; sparse substitution applied.
  std::vector<double> readAccessor(int a, int ncomp, const std::string& what, size_t* countOut = nullptr) const {
    const std::string who = accName(a, what);
    if (a < 0 || size_t(a) >= model.accessors.size())
      error(who + ": accessor " + std::to_string(a) + " does not exist (the file has " + std::to_string(model.accessors.size()) + ")");
    const tinygltf::Accessor& acc = model.accessors[a];
    const int n = componentCount(acc.type), cs = componentSize(acc.componentType);
    if (n != ncomp) error(who + ": type must be " + typeName(ncomp) + ", got " + (n ? typeName(n) : "an unknown type"));
    if (cs == 0) error(who + ": unknown componentType " + std::to_string(acc.componentType));
    const size_t elem = size_t(n) * cs;
    // Extents are checked before anything is allocated: the data must lie in the file. An accessor
    // without a bufferView (zeros, optionally sparse) is limited to 2^26 elements.
    const unsigned char* p = nullptr;
    size_t stride = elem;
    if (acc.bufferView >= 0) {
      if (size_t(acc.bufferView) < model.bufferViews.size() && model.bufferViews[acc.bufferView].byteStride) {
        stride = model.bufferViews[acc.bufferView].byteStride;
        if (stride < elem)
          error(who + ": bufferView " + std::to_string(acc.bufferView) + " byteStride " + std::to_string(stride) +
                " is smaller than the element size " + std::to_string(elem));
      }
      if (acc.count > (size_t(1) << 40)) error(who + ": count " + std::to_string(acc.count) + " is too large");
      p = viewData(acc.bufferView, acc.byteOffset, acc.count, elem, stride, who);
    } else if (acc.count > (size_t(1) << 26)) {
      error(who + ": count " + std::to_string(acc.count) + " without a bufferView is too large (at most 2^26)");
    }
    std::vector<double> out(acc.count * size_t(n), 0.0);
    if (p) {
      for (size_t i = 0; i < acc.count; ++i)
        for (int k = 0; k < n; ++k) out[i * n + k] = decode(p + i * stride + size_t(k) * cs, acc.componentType, acc.normalized);
    }
    if (acc.sparse.isSparse) {
      const size_t sc = size_t(std::max(0, acc.sparse.count));
      const int ict = acc.sparse.indices.componentType, ics = componentSize(ict);
      if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        error(who + ": sparse indices must be unsigned byte, short or int");
      const unsigned char* ip = viewData(acc.sparse.indices.bufferView, size_t(std::max(0, acc.sparse.indices.byteOffset)), sc,
                                         size_t(ics), size_t(ics), who + " sparse indices");
      const unsigned char* vp = viewData(acc.sparse.values.bufferView, size_t(std::max(0, acc.sparse.values.byteOffset)), sc,
                                         elem, elem, who + " sparse values");
      for (size_t i = 0; i < sc; ++i) {
        const size_t idx = size_t(decode(ip + i * ics, ict, false));
        if (idx >= acc.count)
          error(who + ": sparse index " + std::to_string(idx) + " (element " + std::to_string(i) + ") is out of range (count " +
                std::to_string(acc.count) + ")");
        for (int k = 0; k < n; ++k) out[idx * n + k] = decode(vp + i * elem + size_t(k) * cs, acc.componentType, acc.normalized);
      }
    }
    if (countOut) *countOut = acc.count;
    return out;
  }

  // Byte offset of element i of accessor a inside its buffer (for messages).
  std::string byteOffsetOf(int a, size_t i) const {
    const tinygltf::Accessor& acc = model.accessors[a];
    if (acc.bufferView < 0 || size_t(acc.bufferView) >= model.bufferViews.size()) return "";
    const tinygltf::BufferView& v = model.bufferViews[acc.bufferView];
    size_t elem = size_t(componentCount(acc.type)) * componentSize(acc.componentType);
    size_t stride = v.byteStride ? v.byteStride : elem;
    return ", byte offset " + std::to_string(v.byteOffset + acc.byteOffset + i * stride) + " in buffer " + std::to_string(v.buffer);
  }

  std::vector<uint32_t> readIndices(int a, size_t vertexCount, const std::string& what) const {
    const std::string who = accName(a, what);
    if (a < 0 || size_t(a) >= model.accessors.size())
      error(who + ": accessor " + std::to_string(a) + " does not exist (the file has " + std::to_string(model.accessors.size()) + ")");
    const int ct = model.accessors[a].componentType;
    if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      error(who + ": indices must be unsigned byte, short or int (componentType " + std::to_string(ct) + ")");
    if (model.accessors[a].normalized) error(who + ": indices must not be normalized");
    std::vector<double> v = readAccessor(a, 1, what);
    std::vector<uint32_t> out(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      if (!(v[i] < double(vertexCount)))
        error(who + ": index " + std::to_string(uint64_t(v[i])) + " at element " + std::to_string(i) + byteOffsetOf(a, i) +
              " is out of range (the primitive has " + std::to_string(vertexCount) + " vertices)");
      out[i] = uint32_t(v[i]);
    }
    return out;
  }

  // ------------------------------------------------------------------------------------------
  // Textures

  // The textures index of glTF texture `tex` (its image), or -1 if the texture has no usable image.
  int textureSource(int tex, const std::string& who) {
    if (tex < 0 || size_t(tex) >= model.textures.size())
      error(who + ": texture " + std::to_string(tex) + " does not exist (the file has " + std::to_string(model.textures.size()) + ")");
    const tinygltf::Texture& t = model.textures[tex];
    int img = t.source;
    if (img < 0) {
      warn(who + ": texture " + std::to_string(tex) + " has no PNG/JPEG source (extension images such as KTX2/WebP are not supported); ignored");
      return -1;
    }
    if (size_t(img) >= model.images.size())
      error(who + ": texture " + std::to_string(tex) + " refers to image " + std::to_string(img) + ", which does not exist (the file has " +
            std::to_string(model.images.size()) + ")");
    if (imageTexture[img] >= 0) return imageTexture[img];
    const tinygltf::Image& im = model.images[img];
    TextureSource s;
    std::string ext;
    if (im.mimeType == "image/png") ext = ".png";
    else if (im.mimeType == "image/jpeg") ext = ".jpg";
    std::string stem = im.name.empty() ? "image" + std::to_string(img) : im.name;
    const bool external = !im.uri.empty() && im.uri.rfind("data:", 0) != 0;
    if (external) {
      std::string uri = im.uri;
      // URIs are percent-encoded
      std::string dec;
      for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) && std::isxdigit(uint8_t(uri[i + 2]))) {
          dec += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
          i += 2;
        } else {
          dec += uri[i];
        }
      }
      fs::path p = fs::path(path).parent_path() / dec;
      std::error_code ec;
      if (!fs::is_regular_file(p, ec))
        error("image " + std::to_string(img) + quote(im.name) + ": file '" + p.string() + "' (uri '" + im.uri + "') not found");
      s.file = p.string();
      if (ext.empty()) ext = p.extension().string();
      s.name = fs::path(dec).filename().string();
    } else {
      if (im.image.empty())
        error("image " + std::to_string(img) + quote(im.name) + ": no image data (" +
              (im.bufferView >= 0 ? "bufferView " + std::to_string(im.bufferView) : std::string("empty data: URI")) + ")");
      s.bytes.assign(reinterpret_cast<const char*>(im.image.data()), im.image.size());
      if (ext.empty()) {
        // sniff the format
        if (s.bytes.size() > 3 && uint8_t(s.bytes[0]) == 0x89 && s.bytes[1] == 'P') ext = ".png";
        else if (s.bytes.size() > 2 && uint8_t(s.bytes[0]) == 0xFF && uint8_t(s.bytes[1]) == 0xD8) ext = ".jpg";
        else error("image " + std::to_string(img) + quote(im.name) + ": unsupported image type '" + im.mimeType + "' (PNG and JPEG are)");
      }
      std::string st = fs::path(stem).stem().string();
      s.name = (st.empty() ? "image" + std::to_string(img) : st) + ext;
    }
    imageTexture[img] = int(d.textures.size());
    d.textures.push_back(std::move(s));
    return imageTexture[img];
  }

  // Adds <texture id type="texref" input_gamma matrix addressing_mode_u/v/> to node for a glTF
  // textureInfo (index, texCoord, extensions); returns false if the texture is unusable.
  bool addTexture(ParamNode& node, int texIndex, const tinygltf::ExtensionMap& ext, const std::string& gamma,
                  const std::string& who, int* texCoord) {
    int id = textureSource(texIndex, who);
    if (id < 0) return false;
    ParamNode& t = node.add("texture");
    t.set("id", std::to_string(id));
    t.set("type", "texref");
    t.set("input_gamma", gamma);
    const tinygltf::Texture& tx = model.textures[texIndex];
    if (tx.sampler >= 0) {
      if (size_t(tx.sampler) >= model.samplers.size())
        error(who + ": texture " + std::to_string(texIndex) + " refers to sampler " + std::to_string(tx.sampler) +
              ", which does not exist (the file has " + std::to_string(model.samplers.size()) + ")");
      const tinygltf::Sampler& s = model.samplers[tx.sampler];
      auto mode = [&](int w) -> std::string {
        if (w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return "clamp";
        if (w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return "mirror";
        if (w != TINYGLTF_TEXTURE_WRAP_REPEAT) error(who + ": sampler " + std::to_string(tx.sampler) + " has an invalid wrap mode " + std::to_string(w));
        return "wrap";
      };
      std::string u = mode(s.wrapS), v = mode(s.wrapT);
      if (u != "wrap") t.set("addressing_mode_u", u);
      if (v != "wrap") t.set("addressing_mode_v", v);
    }
    auto it = ext.find("KHR_texture_transform");
    if (it != ext.end() && it->second.IsObject()) {
      const tinygltf::Value& tt = it->second;
      double ox = 0, oy = 0, rot = 0, sx = 1, sy = 1;
      auto num2 = [&](const char* k, double& a, double& b) {
        if (!tt.Has(k)) return;
        const tinygltf::Value& v = tt.Get(k);
        if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
          error(who + ": KHR_texture_transform " + k + " must be two numbers");
        a = v.Get(0).GetNumberAsDouble();
        b = v.Get(1).GetNumberAsDouble();
      };
      num2("offset", ox, oy);
      num2("scale", sx, sy);
      if (tt.Has("rotation")) {
        if (!tt.Get("rotation").IsNumber()) error(who + ": KHR_texture_transform rotation must be a number");
        rot = tt.Get("rotation").GetNumberAsDouble();
      }
      if (tt.Has("texCoord") && tt.Get("texCoord").IsNumber()) *texCoord = tt.Get("texCoord").GetNumberAsInt();
      // uv' = T(offset) R(rotation) S(scale) uv, R = [cos sin; -sin cos] (the extension's definition)
      const double c = std::cos(rot), sn = std::sin(rot);
      const float m[6] = {float(c * sx), float(sn * sy), float(ox), float(-sn * sx), float(c * sy), float(oy)};
      for (float f : m)
        if (!std::isfinite(f)) error(who + ": KHR_texture_transform gives a non-finite matrix");
      t.set("matrix", formatFloats(m, 6));
    }
    return true;
  }

  // ------------------------------------------------------------------------------------------
  // Materials

  struct MatInfo {
    int uvSet = 0;         // the TEXCOORD_n its textures use
    bool normalMap = false;
    bool emissive = false;
  };
  std::map<int, MatInfo> matInfo;  // by material id

  static double extNumber(const tinygltf::ExtensionMap& ext, const char* e, const char* k, double def) {
    auto it = ext.find(e);
    if (it == ext.end() || !it->second.IsObject() || !it->second.Has(k)) return def;
    const tinygltf::Value& v = it->second.Get(k);
    return v.IsNumber() ? v.GetNumberAsDouble() : def;
  }

  int material(int gi) {
    auto found = materialId.find(gi);
    if (found != materialId.end()) return found->second;
    if (gi >= 0 && size_t(gi) >= model.materials.size())
      error("material " + std::to_string(gi) + " does not exist (the file has " + std::to_string(model.materials.size()) + ")");
    const int id = gi >= 0 ? gi : int(model.materials.size());
    materialId[gi] = id;
    MaterialDef def;
    def.id = id;
    def.type = "gltf";
    def.node.name = "material";
    MatInfo info;
    ParamNode& n = def.node;
    if (gi < 0) {
      // glTF's default material: base colour 1, metallic 1, roughness 1.
      def.name = "gltf_default";
      n.add("color").setVal(Vec3(1.0f));
      n.add("metalness").setVal(1.0f);
      n.add("roughness").setVal(1.0f);
      d.materials.push_back(std::move(def));
      matInfo[id] = info;
      return id;
    }
    const tinygltf::Material& m = model.materials[gi];
    const std::string who = "material " + std::to_string(gi) + quote(m.name);
    def.name = m.name.empty() ? "material" + std::to_string(gi) : m.name;
    std::set<int> uvSets;
    auto checkFinite = [&](double v, const char* what) {
      if (!std::isfinite(v)) error(who + ": " + what + " is not a finite number");
      return float(v);
    };
    const auto& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4) error(who + ": baseColorFactor must have 4 numbers");
    Vec3 base(checkFinite(pbr.baseColorFactor[0], "baseColorFactor"), checkFinite(pbr.baseColorFactor[1], "baseColorFactor"),
              checkFinite(pbr.baseColorFactor[2], "baseColorFactor"));
    const float alpha = checkFinite(pbr.baseColorFactor[3], "baseColorFactor");
    ParamNode& color = n.add("color");
    color.setVal(base);
    ParamNode baseTex("x");
    bool hasBaseTex = false;
    if (pbr.baseColorTexture.index >= 0) {
      int tc = pbr.baseColorTexture.texCoord;
      hasBaseTex = addTexture(baseTex, pbr.baseColorTexture.index, pbr.baseColorTexture.extensions, "srgb", who + " baseColorTexture", &tc);
      if (hasBaseTex) {
        color.children.push_back(baseTex.children.back());
        uvSets.insert(tc);
      }
    }
    n.add("metalness").setVal(std::clamp(checkFinite(pbr.metallicFactor, "metallicFactor"), 0.0f, 1.0f));
    n.add("roughness").setVal(std::clamp(checkFinite(pbr.roughnessFactor, "roughnessFactor"), 0.0f, 1.0f));
    if (pbr.metallicRoughnessTexture.index >= 0) {
      int tc = pbr.metallicRoughnessTexture.texCoord;
      ParamNode tmp("metallic_roughness");
      if (addTexture(tmp, pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.extensions, "1",
                     who + " metallicRoughnessTexture", &tc)) {
        n.children.push_back(std::move(tmp));
        uvSets.insert(tc);
      }
    }
    if (m.normalTexture.index >= 0) {
      int tc = m.normalTexture.texCoord;
      ParamNode tmp("normal_map");
      if (addTexture(tmp, m.normalTexture.index, m.normalTexture.extensions, "1", who + " normalTexture", &tc)) {
        n.children.push_back(std::move(tmp));
        n.add("normal_scale").setVal(checkFinite(m.normalTexture.scale, "normalTexture.scale"));
        uvSets.insert(tc);
        info.normalMap = true;
      }
    }
    if (m.occlusionTexture.index >= 0)
      note("occlusion textures are ignored (the path tracer computes occlusion itself)");
    // Alpha
    if (m.alphaMode == "MASK" || m.alphaMode == "BLEND") {
      n.add("alpha_mode").set("val", m.alphaMode == "MASK" ? "mask" : "blend");
      ParamNode& a = n.add("alpha");
      a.setVal(std::clamp(alpha, 0.0f, 1.0f));
      if (hasBaseTex) a.children.push_back(baseTex.children.back());
      if (m.alphaMode == "MASK") n.add("alpha_cutoff").setVal(checkFinite(m.alphaCutoff, "alphaCutoff"));
    } else if (m.alphaMode != "OPAQUE" && !m.alphaMode.empty()) {
      error(who + ": alphaMode must be OPAQUE, MASK or BLEND, got '" + m.alphaMode + "'");
    }
    // KHR_materials_ior
    double ior = extNumber(m.extensions, "KHR_materials_ior", "ior", 1.5);
    if (ior == 0) {
      warn(who + ": KHR_materials_ior ior = 0 (an infinitely dense interface) is not supported; 1.5 used");
      ior = 1.5;
    }
    if (!(ior >= 1.0) || !std::isfinite(ior)) error(who + ": KHR_materials_ior ior must be >= 1, got " + std::to_string(ior));
    if (ior != 1.5) n.add("fresnel_ior").setVal(float(ior));
    // KHR_materials_transmission
    auto tr = m.extensions.find("KHR_materials_transmission");
    if (tr != m.extensions.end() && tr->second.IsObject()) {
      const float t = std::clamp(checkFinite(extNumber(m.extensions, "KHR_materials_transmission", "transmissionFactor", 0.0), "transmissionFactor"), 0.0f, 1.0f);
      ParamNode tmp("transmission");
      tmp.setVal(t);
      if (tr->second.Has("transmissionTexture")) {
        const tinygltf::Value& ti = tr->second.Get("transmissionTexture");
        if (!ti.IsObject() || !ti.Has("index") || !ti.Get("index").IsNumber()) error(who + ": transmissionTexture needs an index");
        int tc = ti.Has("texCoord") && ti.Get("texCoord").IsNumber() ? ti.Get("texCoord").GetNumberAsInt() : 0;
        tinygltf::ExtensionMap te;
        if (ti.Has("extensions") && ti.Get("extensions").IsObject())
          for (const auto& k : ti.Get("extensions").Keys()) te[k] = ti.Get("extensions").Get(k);
        if (addTexture(tmp, ti.Get("index").GetNumberAsInt(), te, "1", who + " transmissionTexture", &tc)) uvSets.insert(tc);
      }
      if (t > 0 || !tmp.children.empty()) n.children.push_back(std::move(tmp));
    }
    for (const auto& [k, v] : m.extensions)
      if (!kSupportedExtensions.count(k)) warn(who + ": material extension " + k + " is not supported; ignored");
    // Emission: a light on every instance of a primitive with this material (primitiveLights).
    if (m.emissiveFactor.size() != 3) error(who + ": emissiveFactor must have 3 numbers");
    const double strength = extNumber(m.extensions, "KHR_materials_emissive_strength", "emissiveStrength", 1.0);
    if (!(strength >= 0) || !std::isfinite(strength)) error(who + ": emissiveStrength must be a non-negative number");
    Vec3 e(checkFinite(m.emissiveFactor[0], "emissiveFactor"), checkFinite(m.emissiveFactor[1], "emissiveFactor"),
           checkFinite(m.emissiveFactor[2], "emissiveFactor"));
    info.emissive = maxComponent(e) > 0 && strength > 0;
    if (info.emissive) {
      ParamNode em("light");
      ParamNode& c = em.add("intensity").add("color");
      c.setVal(e);
      if (m.emissiveTexture.index >= 0) {
        int tc = m.emissiveTexture.texCoord;
        ParamNode tmp("x");
        if (addTexture(tmp, m.emissiveTexture.index, m.emissiveTexture.extensions, "srgb", who + " emissiveTexture", &tc)) {
          c.children.push_back(tmp.children.back());
          uvSets.insert(tc);
        }
      }
      em.children[0].add("multiplier").setVal(float(strength));
      emissionNodes[id] = em;
    }
    if (uvSets.size() > 1)
      warn(who + ": its textures use several TEXCOORD sets; TEXCOORD_" + std::to_string(*uvSets.begin()) + " is used for all");
    info.uvSet = uvSets.empty() ? 0 : *uvSets.begin();
    d.materials.push_back(std::move(def));
    matInfo[id] = info;
    return id;
  }
  std::map<int, ParamNode> emissionNodes;  // material id -> area light element

  // ------------------------------------------------------------------------------------------
  // Meshes

  int primitiveMesh(int mi, int pi) {
    auto key = std::make_pair(mi, pi);
    auto it = primMesh.find(key);
    if (it != primMesh.end()) return it->second;
    const tinygltf::Mesh& gm = model.meshes[mi];
    const tinygltf::Primitive& p = gm.primitives[pi];
    const std::string who = "mesh " + std::to_string(mi) + quote(gm.name) + " primitive " + std::to_string(pi);
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode == TINYGLTF_MODE_POINTS || mode == TINYGLTF_MODE_LINE || mode == TINYGLTF_MODE_LINE_LOOP ||
        mode == TINYGLTF_MODE_LINE_STRIP) {
      warn(who + ": points and lines are not rendered (only triangles)");
      return primMesh[key] = -1;
    }
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
      error(who + ": unknown primitive mode " + std::to_string(mode));
    if (!p.targets.empty()) warn(who + ": morph targets are not supported; the base shape is rendered");
    if (p.attributes.count("COLOR_0"))
      warn(who + ": vertex colours (COLOR_0) are not supported; the material's base colour is used alone");
    if (p.extensions.count("KHR_draco_mesh_compression"))
      error(who + ": KHR_draco_mesh_compression is not supported");
    auto attr = [&](const char* name) {
      auto a = p.attributes.find(name);
      return a == p.attributes.end() ? -1 : a->second;
    };
    const int posA = attr("POSITION");
    if (posA < 0) error(who + ": has no POSITION attribute");
    const int matId = material(p.material);
    const MatInfo info = matInfo[matId];

    Mesh m;
    m.name = (gm.name.empty() ? "mesh" + std::to_string(mi) : gm.name) + (gm.primitives.size() > 1 ? "_" + std::to_string(pi) : "");
    size_t V = 0;
    std::vector<double> P = readAccessor(posA, 3, "POSITION of " + who, &V);
    m.positions.resize(V);
    for (size_t i = 0; i < V; ++i) {
      const Vec3 v(static_cast<float>(P[3 * i]), static_cast<float>(P[3 * i + 1]), static_cast<float>(P[3 * i + 2]));
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        error(accName(posA, "POSITION of " + who) + ": element " + std::to_string(i) + byteOffsetOf(posA, i) +
              " is not a finite position");
      m.positions[i] = v;
    }
    // Indices and triangulation.
    std::vector<uint32_t> idx;
    if (p.indices >= 0) {
      idx = readIndices(p.indices, V, "indices of " + who);
    } else {
      idx.resize(V);
      for (size_t i = 0; i < V; ++i) idx[i] = uint32_t(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (idx.size() % 3)
        error((p.indices >= 0 ? accName(p.indices, "indices of " + who) : who) + ": " + std::to_string(idx.size()) +
              " vertices do not form whole triangles");
      m.indices = std::move(idx);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 2; i < idx.size(); ++i) {
        uint32_t a = idx[i - 2], b = idx[i - 1], c = idx[i];
        if (i % 2) std::swap(a, b);
        m.indices.insert(m.indices.end(), {a, b, c});
      }
    } else {
      for (size_t i = 2; i < idx.size(); ++i) m.indices.insert(m.indices.end(), {idx[0], idx[i - 1], idx[i]});
    }
    if (m.indices.empty()) {
      warn(who + ": has no triangles");
      return primMesh[key] = -1;
    }
    // Normals: given (normalised; broken ones repaired from the faces) or generated.
    const int nA = attr("NORMAL");
    std::vector<Vec3> faceAcc;
    auto faceNormals = [&]() -> const std::vector<Vec3>& {
      if (faceAcc.empty()) {
        faceAcc.assign(V, Vec3(0.0f));
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
          const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
          Vec3 fn = cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);  // area-weighted
          faceAcc[a] += fn, faceAcc[b] += fn, faceAcc[c] += fn;
        }
      }
      return faceAcc;
    };
    m.normals.resize(V);
    std::vector<double> N;
    if (nA >= 0) {
      size_t cnt = 0;
      N = readAccessor(nA, 3, "NORMAL of " + who, &cnt);
      if (cnt != V) error(accName(nA, "NORMAL of " + who) + ": count " + std::to_string(cnt) + " differs from POSITION's " + std::to_string(V));
    }
    for (size_t i = 0; i < V; ++i) {
      Vec3 n = nA >= 0 ? Vec3(float(N[3 * i]), float(N[3 * i + 1]), float(N[3 * i + 2])) : Vec3(0.0f);
      float l = length(n);
      if (!(l > 0) || !std::isfinite(l)) {
        n = normalize(faceNormals()[i]);
        if (!(dot(n, n) > 0)) n = Vec3(0, 1, 0);
      } else {
        n = n / l;
      }
      m.normals[i] = n;
    }
    // Texture coordinates: the set the material's textures use.
    const std::string uvName = "TEXCOORD_" + std::to_string(info.uvSet);
    const int uvA = attr(uvName.c_str());
    if (uvA >= 0) {
      size_t cnt = 0;
      std::vector<double> T = readAccessor(uvA, 2, uvName + " of " + who, &cnt);
      if (cnt != V) error(accName(uvA, uvName + " of " + who) + ": count " + std::to_string(cnt) + " differs from POSITION's " + std::to_string(V));
      m.texcoords.resize(V);
      for (size_t i = 0; i < V; ++i) {
        float u = float(T[2 * i]), v = float(T[2 * i + 1]);
        m.texcoords[i] = {std::isfinite(u) ? u : 0.0f, std::isfinite(v) ? v : 0.0f};
      }
    } else if (info.uvSet != 0) {
      warn(who + ": its material uses " + uvName + ", which the primitive does not have");
    }
    // Tangents: as given (normal maps use the uv frame of the triangle, shading_normal.h).
    const int tA = attr("TANGENT");
    if (tA >= 0) {
      size_t cnt = 0;
      std::vector<double> T = readAccessor(tA, 4, "TANGENT of " + who, &cnt);
      if (cnt != V) error(accName(tA, "TANGENT of " + who) + ": count " + std::to_string(cnt) + " differs from POSITION's " + std::to_string(V));
      m.tangents.resize(V);
      for (size_t i = 0; i < V; ++i) {
        const Vec3 t(static_cast<float>(T[4 * i]), static_cast<float>(T[4 * i + 1]), static_cast<float>(T[4 * i + 2]));
        m.tangents[i] = std::isfinite(length(t)) ? t : Vec3(0.0f);
      }
    } else if (info.normalMap && m.texcoords.empty()) {
      warn(who + ": a normal map without texture coordinates cannot be applied");
    }
    m.materialIds.assign(m.triangleCount(), uint32_t(matId));
    const int index = int(d.meshes.size());
    d.meshes.push_back(std::move(m));
    return primMesh[key] = index;
  }

  // ------------------------------------------------------------------------------------------
  // Nodes

  Mat4d localMatrix(const tinygltf::Node& n, int ni) const {
    const std::string who = "node " + std::to_string(ni) + quote(n.name);
    for (const auto* v : {&n.matrix, &n.translation, &n.rotation, &n.scale})
      for (double x : *v)
        if (!std::isfinite(x)) error(who + ": its transform has a non-finite number");
    Mat4d M;
    if (!n.matrix.empty()) {
      if (n.matrix.size() != 16) error(who + ": matrix must have 16 numbers, got " + std::to_string(n.matrix.size()));
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) M.m[r * 4 + c] = n.matrix[size_t(c) * 4 + r];  // column-major
      return M;
    }
    double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
    if (!n.translation.empty()) {
      if (n.translation.size() != 3) error(who + ": translation must have 3 numbers");
      std::copy(n.translation.begin(), n.translation.end(), t);
    }
    if (!n.rotation.empty()) {
      if (n.rotation.size() != 4) error(who + ": rotation must have 4 numbers (a quaternion x y z w)");
      std::copy(n.rotation.begin(), n.rotation.end(), q);
      double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(l > 0)) error(who + ": rotation is a zero quaternion");
      for (double& c : q) c /= l;
    }
    if (!n.scale.empty()) {
      if (n.scale.size() != 3) error(who + ": scale must have 3 numbers");
      std::copy(n.scale.begin(), n.scale.end(), s);
    }
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                         2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                         2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) M.m[r * 4 + c] = R[r * 3 + c] * s[c];
      M.m[r * 4 + 3] = t[r];
    }
    return M;
  }

  void visit(int ni, const Mat4d& parent, std::vector<int>& stack) {
    if (ni < 0 || size_t(ni) >= model.nodes.size())
      error("node " + std::to_string(ni) + " does not exist (the file has " + std::to_string(model.nodes.size()) + ")");
    if (std::find(stack.begin(), stack.end(), ni) != stack.end()) error("node " + std::to_string(ni) + " is its own ancestor (a cycle)");
    if (stack.size() > 1000) error("node " + std::to_string(ni) + ": the node hierarchy is deeper than 1000 levels");
    const tinygltf::Node& n = model.nodes[ni];
    const Mat4d world = parent * localMatrix(n, ni);
    if (n.skin >= 0) warn("node " + std::to_string(ni) + quote(n.name) + ": skinning is not supported; the bind pose is rendered");
    if (n.mesh >= 0) {
      if (size_t(n.mesh) >= model.meshes.size())
        error("node " + std::to_string(ni) + quote(n.name) + ": mesh " + std::to_string(n.mesh) + " does not exist (the file has " +
              std::to_string(model.meshes.size()) + ")");
      const Mat4 wf = world.toFloat();
      for (size_t pi = 0; pi < model.meshes[n.mesh].primitives.size(); ++pi) {
        int mesh = primitiveMesh(n.mesh, int(pi));
        if (mesh < 0) continue;
        Instance inst;
        inst.mesh = mesh;
        inst.matrix = wf;
        const int mat = int(d.meshes[size_t(mesh)].materialIds[0]);
        auto em = emissionNodes.find(mat);
        if (em != emissionNodes.end()) {
          LightDef L;
          std::string matName;
          for (const MaterialDef& md : d.materials)
            if (md.id == mat) matName = md.name;
          L.name = "emission of " + matName + " (node " + std::to_string(ni) + ")";
          L.type = "area";
          L.node = em->second;
          L.matrix = Mat4();
          inst.light = int(d.lights.size());
          d.lights.push_back(std::move(L));
        }
        d.instances.push_back(inst);
      }
    }
    if (n.camera >= 0) {
      if (size_t(n.camera) >= model.cameras.size())
        error("node " + std::to_string(ni) + quote(n.name) + ": camera " + std::to_string(n.camera) + " does not exist (the file has " +
              std::to_string(model.cameras.size()) + ")");
      cameras.push_back({n.camera, ni, world});
    }
    auto lp = n.extensions.find("KHR_lights_punctual");
    if (lp != n.extensions.end() && lp->second.IsObject() && lp->second.Has("light")) {
      const tinygltf::Value& l = lp->second.Get("light");
      if (!l.IsNumber()) error("node " + std::to_string(ni) + quote(n.name) + ": KHR_lights_punctual light must be an index");
      int li = l.GetNumberAsInt();
      if (li < 0 || size_t(li) >= model.lights.size())
        error("node " + std::to_string(ni) + quote(n.name) + ": KHR_lights_punctual light " + std::to_string(li) +
              " does not exist (the file has " + std::to_string(model.lights.size()) + ")");
      lights.push_back({li, ni, world});
    }
    stack.push_back(ni);
    for (int c : n.children) visit(c, world, stack);
    stack.pop_back();
  }

  static std::string gnum(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }

  void punctualLight(const LightPlacement& p) {
    const tinygltf::Light& l = model.lights[p.light];
    const std::string who = "light " + std::to_string(p.light) + quote(l.name);
    LightDef L;
    L.name = l.name.empty() ? "light" + std::to_string(p.light) : l.name;
    Vec3 c(1.0f);
    if (!l.color.empty()) {
      if (l.color.size() != 3) error(who + ": color must have 3 numbers");
      for (double v : l.color)  // (a double beyond the float range does not convert)
        if (!(std::fabs(v) <= std::numeric_limits<float>::max())) error(who + ": color must be non-negative numbers");
      c = Vec3(float(l.color[0]), float(l.color[1]), float(l.color[2]));
    }
    if (!std::isfinite(c.x + c.y + c.z) || !(std::min({c.x, c.y, c.z}) >= 0)) error(who + ": color must be non-negative numbers");
    if (!(l.intensity >= 0) || !(l.intensity <= std::numeric_limits<float>::max()))
      error(who + ": intensity must be a non-negative number within the single-precision range, got " + gnum(l.intensity));
    // KHR_lights_punctual: range, when defined, must be > 0 (tinygltf leaves 0 when it is absent).
    if (!(l.range >= 0) || !std::isfinite(l.range)) error(who + ": range must be a positive number, got " + gnum(l.range));
    if (l.range > 0) warn(who + ": range is ignored (inverse-square falloff without a cut-off)");
    // glTF lights shine along local -Z; Hydra's point/directional lights along local -Y: the light
    // matrix is node-world x (rotation +90 deg about X), which takes -Y to -Z.
    Mat4d rx;
    rx.m[5] = 0, rx.m[6] = -1, rx.m[9] = 1, rx.m[10] = 0;
    L.matrix = (p.world * rx).toFloat();
    ParamNode& n = L.node;
    n.name = "light";
    ParamNode& in = n.add("intensity");
    in.add("color").setVal(c);
    in.add("multiplier").setVal(float(l.intensity));
    if (l.type == "directional") {
      L.type = "directional";
      n.set("shape", "point").set("distribution", "directional");
    } else if (l.type == "point") {
      L.type = "point";
      n.set("shape", "point").set("distribution", "uniform");
    } else if (l.type == "spot") {
      L.type = "point";
      n.set("shape", "point").set("distribution", "spot");
      const double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
      if (!(outer > 0 && outer <= kPi / 2 + 1e-6) || !(inner >= 0 && inner < outer))
        error(who + ": spot cone angles must satisfy 0 <= innerConeAngle < outerConeAngle <= pi/2, got " +
              std::to_string(inner) + ", " + std::to_string(outer));
      // Hydra's spot: full cone angles in degrees, smoothstep between them.
      n.add("falloff_angle").setVal(float(2 * outer * 180 / kPi));
      n.add("falloff_angle2").setVal(float(2 * inner * 180 / kPi));
    } else {
      error(who + ": type must be directional, point or spot, got '" + l.type + "'");
    }
    d.lights.push_back(std::move(L));
  }

  void chooseCamera() {
    const CameraPlacement* chosen = nullptr;
    if (!opt.camera.empty()) {
      for (const auto& c : cameras)
        if (model.cameras[c.camera].name == opt.camera || model.nodes[c.node].name == opt.camera) {
          chosen = &c;
          break;
        }
      if (!chosen) {
        std::vector<std::string> names;
        for (const auto& c : cameras)
          names.push_back("'" + (model.cameras[c.camera].name.empty() ? model.nodes[c.node].name : model.cameras[c.camera].name) + "'");
        error("no camera or camera node named '" + opt.camera + "'; the scene's cameras are: " +
              (names.empty() ? std::string("(none)") : joinNames(names)));
      }
    } else if (opt.cameraIndex >= 0) {
      if (size_t(opt.cameraIndex) >= model.cameras.size())
        error("-cam_id " + std::to_string(opt.cameraIndex) + ": the file has " + std::to_string(model.cameras.size()) +
              " camera(s) (0.." + std::to_string(int(model.cameras.size()) - 1) + ")");
      for (const auto& c : cameras)
        if (c.camera == opt.cameraIndex) {
          chosen = &c;
          break;
        }
      if (!chosen) error("-cam_id " + std::to_string(opt.cameraIndex) + ": camera " + std::to_string(opt.cameraIndex) + " is placed by no node of the scene");
    } else if (!cameras.empty()) {
      chosen = &*std::min_element(cameras.begin(), cameras.end(), [](const CameraPlacement& a, const CameraPlacement& b) { return a.camera < b.camera; });
    }
    d.settings.width = opt.width;
    d.settings.height = opt.width;
    if (!chosen) {
      d.hasCamera = false;
      frameBounds();
      return;
    }
    const tinygltf::Camera& gc = model.cameras[chosen->camera];
    const std::string who = "camera " + std::to_string(chosen->camera) + quote(gc.name);
    if (gc.type == "orthographic")
      error(who + " is orthographic; only perspective cameras are supported (choose another with -cam_id or --camera)");
    if (gc.type != "perspective") error(who + ": type must be perspective or orthographic, got '" + gc.type + "'");
    const auto& pc = gc.perspective;
    if (!(pc.yfov > 0 && pc.yfov < kPi)) error(who + ": yfov must be in (0, pi), got " + std::to_string(pc.yfov));
    Camera& c = d.camera;
    c.fovY = float(pc.yfov * 180 / kPi);
    c.nearClip = pc.znear > 0 ? float(pc.znear) : 0.01f;
    c.farClip = pc.zfar > 0 ? float(pc.zfar) : 1e30f;
    const Mat4 w = chosen->world.toFloat();
    c.position = w.point(Vec3(0.0f));
    Vec3 fwd = normalize(w.vector(Vec3(0, 0, -1)));
    c.up = normalize(w.vector(Vec3(0, 1, 0)));
    float dist = std::max(1.0f, length(c.position));
    c.lookAt = c.position + fwd * dist;
    if (!(length(fwd) > 0) || !(length(c.up) > 0) || !(length(cross(fwd, c.up)) > 1e-6f))
      error(who + " (node " + std::to_string(chosen->node) + "): its transform is degenerate");
    if (pc.aspectRatio > 0 && std::isfinite(pc.aspectRatio))
      d.settings.height = std::max(1, int(std::lround(opt.width / pc.aspectRatio)));
  }

  // No camera in the file: look at the bounds' centre from +Z (glTF's front), slightly above,
  // at a distance that fits the bounding sphere into the 45-degree field of view.
  void frameBounds() {
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const Instance& inst : d.instances)
      for (const Vec3& p : d.meshes[size_t(inst.mesh)].positions) {
        Vec3 q = inst.matrix.point(p);
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
      }
    Vec3 center(0.0f);
    float r = 1;
    if (lo.x <= hi.x) {
      center = (lo + hi) * 0.5f;
      r = std::max(1e-4f, length(hi - lo) * 0.5f);
    }
    Camera& c = d.camera;
    c.fovY = 45;
    const float dist = r / std::sin(0.5f * c.fovY * kPi / 180) * 1.05f;
    const Vec3 dir = normalize(Vec3(0.0f, 0.35f, 1.0f));
    c.position = center + dir * dist;
    c.lookAt = center;
    c.up = Vec3(0, 1, 0);
    c.nearClip = std::max(1e-4f, dist - r) * 0.5f;
    c.farClip = (dist + r) * 2;
  }

  // The extensionsRequired of the file's JSON (a .gltf, or the JSON chunk of a .glb), read without
  // tinygltf: a file that needs an extension this loader lacks (Draco, meshopt) usually fails
  // tinygltf's own checks first (accessors without a bufferView), and the message must name the
  // extension. Empty when the JSON cannot be read.
  std::vector<std::string> requiredExtensions() const {
    std::ifstream f(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::string json = bytes;
    if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
      uint32_t len = 0;
      std::memcpy(&len, bytes.data() + 12, 4);
      if (bytes.compare(16, 4, "JSON") != 0 || len > bytes.size() - 20) return {};
      json = bytes.substr(20, len);
    }
    std::vector<std::string> out;
    const nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("extensionsRequired") && j["extensionsRequired"].is_array())
      for (const auto& e : j["extensionsRequired"])
        if (e.is_string()) out.push_back(e.get<std::string>());
    return out;
  }
  [[noreturn]] void unsupportedRequired(const std::vector<std::string>& names) const {
    error("required extension(s) not supported: " + joinNames(names) + " (supported: " + joinNames(kSupportedExtensions) +
          ")");
  }

  void run() {
    {
      std::error_code ec;
      const std::filesystem::file_status st = std::filesystem::status(path, ec);
      if (!ec && std::filesystem::is_directory(st)) error("is a folder, not a glTF file");
      if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) error("is not a regular file");
    }
    std::ifstream f(path, std::ios::binary);
    if (!f) fail("cannot open '" + path + "'");
    char magic[4] = {0, 0, 0, 0};
    f.read(magic, 4);
    f.close();
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&keepImageBytes, &model);
    loader.SetFsCallbacks({&tinygltf::FileExists, &tinygltf::ExpandFilePath, &readRegularFile, &tinygltf::WriteWholeFile, nullptr});
    std::string err, warnText;
    bool ok = std::memcmp(magic, "glTF", 4) == 0 ? loader.LoadBinaryFromFile(&model, &err, &warnText, path)
                                                  : loader.LoadASCIIFromFile(&model, &err, &warnText, path);
    auto trim = [](std::string s) {
      while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
      for (auto& ch : s)
        if (ch == '\n') ch = ';';
      return s;
    };
    if (!ok) {
      std::vector<std::string> unsupported;
      for (const std::string& e : requiredExtensions())
        if (!kSupportedExtensions.count(e)) unsupported.push_back(e);
      if (!unsupported.empty()) unsupportedRequired(unsupported);
      error("cannot load glTF: " + trim(err.empty() ? warnText : err));
    }
    if (!warnText.empty()) {
      // tinygltf reports a missing external image only as a warning: an error here.
      if (warnText.find("Failed to load external") != std::string::npos || warnText.find("File not found") != std::string::npos)
        error(trim(warnText));
      warn("tinygltf: " + trim(warnText));
    }
    if (model.asset.version.rfind("2.", 0) != 0) error("asset.version is '" + model.asset.version + "'; only glTF 2.x is supported");
    // Extensions.
    std::vector<std::string> missing;
    for (const auto& e : model.extensionsRequired)
      if (!kSupportedExtensions.count(e)) missing.push_back(e);
    if (!missing.empty()) unsupportedRequired(missing);
    for (const auto& e : model.extensionsUsed)
      if (!kSupportedExtensions.count(e)) warn("optional extension " + e + " is not supported; ignored");
    if (!model.animations.empty()) note("animations are ignored (the rest pose is rendered)");
    for (size_t b = 0; b < model.buffers.size(); ++b)
      if (model.buffers[b].data.empty() && !model.buffers[b].uri.empty())
        error("buffer " + std::to_string(b) + " ('" + model.buffers[b].uri + "'): missing or empty");
    imageTexture.assign(model.images.size(), -1);

    // The scene's node tree.
    std::vector<int> roots;
    if (!model.scenes.empty()) {
      int si = model.defaultScene >= 0 ? model.defaultScene : 0;
      if (size_t(si) >= model.scenes.size())
        error("scene " + std::to_string(si) + " does not exist (the file has " + std::to_string(model.scenes.size()) + ")");
      roots = model.scenes[si].nodes;
    } else {
      std::vector<bool> child(model.nodes.size(), false);
      for (const auto& n : model.nodes)
        for (int c : n.children)
          if (c >= 0 && size_t(c) < child.size()) child[c] = true;
      for (size_t i = 0; i < model.nodes.size(); ++i)
        if (!child[i]) roots.push_back(int(i));
    }
    std::vector<int> stack;
    for (int r : roots) visit(r, Mat4d(), stack);
    for (const auto& p : lights) punctualLight(p);
    if (d.instances.empty()) warn("the scene has no triangles");
    if (d.materials.empty()) material(-1);  // at least one material (Hydra scenes always have one)
    // Emissive surfaces alone (display panels, labels, accents) rarely light a glTF asset: like glTF
    // viewers, the default environment is added whenever the file has no punctual light.
    if (lights.empty() && opt.defaultLight) {
      const bool emissiveOnly = !d.lights.empty();  // the lights so far are emissive surfaces
      LightDef L;
      L.name = "default environment";
      L.type = "sky";
      L.node.name = "light";
      L.node.set("shape", "point").set("distribution", "uniform");
      ParamNode& in = L.node.add("intensity");
      in.add("color").setVal(Vec3(1.0f));
      in.add("multiplier").setVal(opt.defaultLightRadiance);
      d.lights.push_back(std::move(L));
      note(std::string(emissiveOnly ? "the file has no punctual light (only emissive surfaces)" : "the file has no light") +
           ": a uniform white environment of radiance " + formatFloat(opt.defaultLightRadiance) +
           " is added (--no-default-light turns it off)");
    }
    chooseCamera();
    d.settings.spp = 16;
  }
};

}  // namespace

SceneDescription describeGltf(const std::string& path, const GltfOptions& opt) {
  Gltf g;
  g.path = path;
  g.opt = opt;
  g.d.path = path;
  g.d.strict = opt.strict;
  g.run();
  return std::move(g.d);
}

std::unique_ptr<Scene> loadGltfScene(const std::string& path, const GltfOptions& opt) {
  std::string dir = fs::path(path).parent_path().string();
  return buildScene(describeGltf(path, opt), dir.empty() ? "." : dir);
}

}  // namespace hf
