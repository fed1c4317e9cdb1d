// The scene builder's internals (scene_io/scene_builder.h is its interface): one build of a Scene from
// a scene document (scene_io/param_node.h), whether Hydra XML was parsed into it or glTF translated
// into it. Structure: index every library by id, then build in dependency order: spectra, meshes,
// scene instances, the materials the instances use (plugins; referenced materials on demand), lights
// (plugins, one per instance_light), camera, render settings. Textures are read when a material or
// light first references them. Library entries that nothing references (textures, procedural
// textures, materials) are skipped without loading them; a recognised feature that is not
// implemented is a located warning (diagnostics.h). Files:
//   numbers.cpp         the number, integer and blank-value readers (one set for every format)
//   element_reader.cpp  the strict reader of one material or light element (ElementReader)
//   libraries.cpp       spectra, meshes, materials
//   textures.cpp        textures_lib entries, image and spectral textures, procedural textures
//   scene.cpp           instances, lights, camera, render settings; the build order
#pragma once
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "hydra_core/base/diagnostics.h"
#include "hydra_core/base/error.h"
#include "hydra_core/render/scene.h"
#include "hydra_core/shading/light.h"
#include "hydra_core/shading/material.h"
#include "hydra_core/shading/procedural_texture.h"
#include "hydra_core/shading/spectral_texture.h"
#include "hydra_core/shading/texture.h"
#include "scene_io/param_node.h"
#include "scene_io/scene_builder.h"
#include "scene_io/scene_description.h"

namespace hf::scene_builder {

namespace fs = std::filesystem;

// Numbers (numbers.cpp): Hydra XML's value syntax, whatever the source format.
std::vector<std::string> splitWs(const std::string& s);
float toFloat(const std::string& w, const SourceLoc& loc, const std::string& what);
std::vector<float> toFloats(const std::string& s, const SourceLoc& loc, const std::string& what);
long toInt(const std::string& s0, const SourceLoc& loc, const std::string& what);
bool isBlank(const char* s);

// The document being built, with the file that names it in messages.
struct Document {
  std::string file;
  ParamNode root;     // the document as located nodes
  ParamNodeView top;  // the node whose children are the libraries
  SourceLoc loc(const ParamNodeView& n) const { return SourceLoc{file, n ? n.line() : 0}; }
};


// One textures_lib entry. Nothing is read from disk until a material or light references it
// (Loader::texture): unused entries are skipped without loading.
struct TexEntry {
  ParamNodeView node;
  std::string path;
  bool procedural = false;  // type="proc": <code file="...c" loc="data/proctex_N.c"/>
  bool prepared = false;    // spectral detection / spectral_bands loading done
  std::map<float, std::shared_ptr<const Texture>> byGamma;
  std::shared_ptr<const SpectralTexture> spectral;  // spectral EXR / spectral_bands entries
};

struct Loader;

// Strict reader of one <material>/<light> element: records which elements were read.
class ElementReader {
 public:
  ElementReader(Loader& L, ParamNodeView root) : L_(L), root_(root) {}
  ParamNodeView find(const std::string& path) const;
  void markUsed(ParamNodeView n);
  void markSubtree(ParamNodeView n);
  SourceLoc locOf(const std::string& path) const;
  float readFloat(const std::string& path, float def);
  Vec3 readVec3(const std::string& path, const Vec3& def);
  std::string readAttr(const std::string& path, const std::string& attr, const std::string& def);
  SpectralParam readSpectral(const std::string& path, const SpectralParam& def, RGBUsage usage);
  std::shared_ptr<const Texture> readTexture(const std::string& path);
  TextureRef textureRef(ParamNodeView tex, float gammaOverride = 0.0f);
  bool readTextureRef(const std::string& path, TextureRef& out, float gammaOverride);
  // Fails on the first element below root that nothing read. Then every attribute of the root and of
  // the value elements read (<reflectance val=...>) that nothing read is a located warning naming it
  // and the nearest name read there (an error under --strict); `rootAttrs` are the root's attributes
  // the loader itself reads (id, name, type, ...).
  void finish(const std::string& what, const std::vector<std::string>& rootAttrs = {}) const;
  // The paths asked for so far (read or not), in order.
  const std::vector<std::string>& readPaths() const { return read_; }

 protected:
  std::vector<float> values(ParamNodeView n, const std::string& path);
  Loader& L_;
  ParamNodeView root_;
  std::set<const void*> used_;
  std::vector<std::string> read_;  // paths read, for the error message
  // Elements read through getAttr ("attribute-style", e.g. <size half_length half_width/>): every
  // attribute they carry must have been read (typos in attribute names never pass silently).
  std::map<const void*, std::set<std::string>> readAttrs_;
  std::set<const void*> attrStyle_;
  std::set<const void*> valueNodes_;  // elements whose value was read (values()): attributes checked
};

struct Loader {
  LoadOptions opt;
  Document x;
  // A description built in memory (buildSceneFromDocument): geometry_lib mesh i and textures_lib entry
  // i come from mem->meshes[i] and mem->textures[i] instead of files.
  SceneDescription* mem = nullptr;
  Scene* scene = nullptr;
  Diagnostics diag;
  std::string dir;

  std::map<int, ParamNodeView> spectrumNodes, textureNodes, meshNodes, materialNodes, lightNodes;
  std::map<int, std::shared_ptr<const TabulatedSpectrum>> spectra;
  std::map<int, TexEntry> textures;
  std::map<int, int> meshIndex;
  std::vector<int> materialState;  // 0 = not built, 1 = building, 2 = built
  std::vector<ParamNodeView> materialByIndex;

  std::string resolve(const std::string& loc) const {
    if (loc.empty()) return loc;
    fs::path p(loc);
    if (p.is_absolute()) return loc;
    return (fs::path(dir) / p).lexically_normal().string();
  }
  // A referenced file (mesh, texture, IES profile): from the virtual file system, else a regular
  // file on disk (a folder, a device such as /dev/zero or a FIFO is refused, never read).
  std::string read(const std::string& path, const SourceLoc& loc) const {
    if (opt.readFile)
      if (auto b = opt.readFile(path)) return *b;
    std::error_code ec;
    fs::file_status st = fs::status(path, ec);
    if (!ec && fs::is_directory(st)) fail(loc, "'" + path + "' is a folder, not a file");
    if (!ec && fs::exists(st) && !fs::is_regular_file(st)) fail(loc, "'" + path + "' is not a regular file");
    return readFileBytes(path, opt, loc);
  }
  bool existsOnDisk(const std::string& path) const {
    std::error_code ec;
    return fs::is_regular_file(path, ec);
  }
  bool inVfs(const std::string& path, std::string* bytes) const {
    if (!opt.readFile) return false;
    auto b = opt.readFile(path);
    if (!b) return false;
    if (bytes) *bytes = std::move(*b);
    return true;
  }

  int intAttr(ParamNodeView n, const char* a, const std::string& what) {
    ParamAttrView at = n.attribute(a);
    if (!at) fail(x.loc(n), "<" + std::string(n.name()) + "> needs attribute '" + a + "'" + what);
    return int(toInt(at.value(), x.loc(n), std::string("attribute '") + a + "'"));
  }
  int intAttrOr(ParamNodeView n, const char* a, int def) {
    ParamAttrView at = n.attribute(a);
    if (!at || isBlank(at.value())) return def;
    return int(toInt(at.value(), x.loc(n), std::string("attribute '") + a + "'"));
  }

  void indexLib(const char* lib, const char* elem, std::map<int, ParamNodeView>& out) {
    for (auto l : x.top.children(lib))
      for (auto n : l.children(elem)) {
        int id = intAttr(n, "id", "");
        auto [it, fresh] = out.emplace(id, n);
        if (!fresh)
          fail(x.loc(n), std::string("duplicate ") + elem + " id " + std::to_string(id) + " (first at line " +
                             std::to_string(x.loc(it->second).line) + ")");
      }
  }

  std::shared_ptr<const TabulatedSpectrum> spectrum(int id, const SourceLoc& where) {
    auto it = spectra.find(id);
    if (it == spectra.end())
      fail(where, "spectrum id " + std::to_string(id) + " is not in spectra_lib" +
                      (spectra.empty() ? std::string(" (no spectra defined)") : ""));
    return it->second;
  }
  TexEntry& textureEntry(int id, const SourceLoc& where);
  void prepareTexture(int id, TexEntry& e);
  std::shared_ptr<const Texture> texture(int id, float gamma, const SourceLoc& where);
  TextureRef proceduralRef(int id, ParamNodeView texref);
  uint32_t proceduralRefs = 0;  // procedural references created so far (their stream keys)

  void loadSpectra();
  void indexTextures();
  void loadMeshes();
  void loadMaterials();
  int materialIndex(int id, const SourceLoc& where);
  const Material* material(int id, const SourceLoc& where);
  void buildMaterial(int index);
  std::set<int> usedMaterialIds;  // after remaps, from the instances' meshes (loadScene)
  void loadScene();
  void loadCamera();
  void loadRender();
  Mat4 matrixAttr(ParamNodeView n, const char* attr);
  // An element whose attributes are all known (<instance>, <instance_light>, a material's value
  // element, ...): an attribute outside `known` is a located warning naming it and the nearest known
  // name (an error under --strict); a `required` one that is absent while a near miss is present is
  // an error. `label` names the element in the message (default <its name>), `context` adds where
  // it is (" in material 'm' (type 'diffuse')").
  void checkAttributes(ParamNodeView n, const std::vector<std::string>& known,
                       const std::vector<std::string>& required = {}, const std::string& label = "",
                       const std::string& context = "") {
    const std::string elem = label.empty() ? std::string(n.name()) : label;
    for (const std::string& r : required)
      if (!n.attribute(r.c_str()))
        for (ParamAttrView a : n.attributes())
          if (std::find(known.begin(), known.end(), a.name()) == known.end() &&
              nearestName(a.name(), std::vector<std::string>{r}) == r)
            fail(x.loc(n), "<" + elem + "> has no attribute '" + r + "' but an unknown '" + a.name() +
                               "' (did you mean '" + r + "'?)");
    for (ParamAttrView a : n.attributes()) {
      if (std::find(known.begin(), known.end(), a.name()) != known.end()) continue;
      const std::string near = nearestName(a.name(), known);
      diag.unsupported(x.loc(n), elem + "@" + a.name(),
                       "attribute '" + std::string(a.name()) + "' of <" + elem + ">" + context +
                           " is not read; it is ignored" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
  }

  // instance_light data for the lights
  struct LightInst {
    ParamNodeView node;  // <instance_light>
    int id = -1, lightId = -1;
    Mat4 matrix;
  };
  std::vector<LightInst> lightInsts;
  void buildLights();
  std::vector<SourceLoc> lightLocs;  // per scene->lights entry: its lights_lib node
};

// MaterialInput / LightInput implementations

// What MaterialInput and LightInput read alike from their element.
template <class Input>
class ElementInput : public Input, public ElementReader {
 public:
  ElementInput(Loader& L, ParamNodeView n, int id) : ElementReader(L, n), id_(id), name_(n.attribute("name").value()) {}
  int id() const override { return id_; }
  const std::string& name() const override { return name_; }
  SourceLoc loc(const std::string& path) const override { return locOf(path); }
  bool has(const std::string& path) const override { return bool(find(path)); }
  float getFloat(const std::string& path, float def) override { return readFloat(path, def); }
  Vec3 getVec3(const std::string& path, const Vec3& def) override { return readVec3(path, def); }
  std::string getAttr(const std::string& path, const std::string& attr, const std::string& def) override {
    return readAttr(path, attr, def);
  }
  SpectralParam getSpectral(const std::string& path, const SpectralParam& def, RGBUsage usage) override {
    return readSpectral(path, def, usage);
  }
  void unsupported(const std::string& path, const std::string& kind, const std::string& what) override {
    L_.diag.unsupported(locOf(path), kind, what);
  }
  std::string resolvePath(const std::string& loc) const override { return L_.resolve(loc); }
  std::string readFile(const std::string& loc) const override { return L_.read(L_.resolve(loc), L_.x.loc(root_)); }

 protected:
  int id_;
  std::string name_;
};

class MaterialInputImpl : public ElementInput<MaterialInput> {
 public:
  using ElementInput::ElementInput;
  using ElementInput::loc;
  SourceLoc loc() const override { return L_.x.loc(root_); }
  bool getTexture(const std::string& path, TextureRef& out, float gamma) override {
    return readTextureRef(path, out, gamma);
  }
  const Material* getMaterialAttr(const std::string& path, const std::string& attr) override {
    const std::string v = readAttr(path, attr, "");
    if (v.empty()) return nullptr;
    return L_.material(int(toInt(v, locOf(path), "attribute '" + attr + "'")), locOf(path));
  }
  const Material* getMaterial(const std::string& path) override {
    read_.push_back(path + "@id");
    ParamNodeView n = find(path);
    if (!n) fail(loc(), "material '" + name_ + "' needs <" + path + " id=.../>");
    markSubtree(n);
    return L_.material(L_.intAttr(n, "id", " (a material id)"), L_.x.loc(n));
  }
};

class LightInputImpl : public ElementInput<LightInput> {
 public:
  LightInputImpl(Loader& L, ParamNodeView n, int id, const Mat4& m, std::vector<Triangle> tris)
      : ElementInput(L, n, id), m_(m), tris_(std::move(tris)) {}
  std::shared_ptr<const Texture> getTexture(const std::string& path) override { return readTexture(path); }
  const Mat4& matrix() const override { return m_; }
  std::vector<Triangle> meshTriangles() const override { return tris_; }

 private:
  Mat4 m_;
  std::vector<Triangle> tris_;
};

// <render_settings> (scene.cpp): the elements given override `s` and replace `spec`; what nothing
// reads is a warning through diag (an error under --strict).
void readRenderSettings(const Document& x, ParamNodeView rs, RenderSettings& s, IntegratorSpec& spec, Diagnostics& diag);

// Builds the whole scene from L.x in dependency order (scene.cpp).
void buildAll(Loader& L, Scene& scene);

}  // namespace hf::scene_builder
