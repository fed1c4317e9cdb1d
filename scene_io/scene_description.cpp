// SceneDescription -> Scene (buildScene) and -> Hydra XML files (writeHydraScene). The parameter
// semantics of the in-memory MaterialInput/LightInput below are those of the Hydra XML loader
// (hydra_loader.cpp ElementReader): the same value forms ("val" with 1, 3 or 4 numbers, a
// <texture> child multiplies), the same number parsing (strtod, then float), so that a description
// built directly and one written and read back as Hydra XML make identical plugins.
#include "scene_description.h"
#include "hydra_core/geometry/scene_bounds.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "scene_io/image/output_files.h"
#include "scene_io/hydra/vsgf.h"
#include "scene_io/image/texture_files.h"

namespace hf {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// ParamNode

ParamNode& ParamNode::add(const std::string& childName) {
  children.emplace_back(childName);
  return children.back();
}
ParamNode& ParamNode::set(const std::string& a, const std::string& value) {
  for (auto& kv : attrs)
    if (kv.first == a) {
      kv.second = value;
      return *this;
    }
  attrs.emplace_back(a, value);
  return *this;
}
ParamNode& ParamNode::setVal(float v) { return set("val", formatFloat(v)); }
ParamNode& ParamNode::setVal(const Vec3& v) {
  const float f[3] = {v.x, v.y, v.z};
  return set("val", formatFloats(f, 3));
}
const std::string* ParamNode::attr(const std::string& a) const {
  for (const auto& kv : attrs)
    if (kv.first == a) return &kv.second;
  return nullptr;
}
const ParamNode* ParamNode::child(const std::string& n) const {
  for (const auto& c : children)
    if (c.name == n) return &c;
  return nullptr;
}
const ParamNode* ParamNode::find(const std::string& path) const {
  const ParamNode* n = this;
  size_t s = 0;
  while (n && s < path.size()) {
    size_t e = path.find('/', s);
    if (e == std::string::npos) e = path.size();
    n = n->child(path.substr(s, e - s));
    s = e + 1;
  }
  return n;
}

namespace {

// Hydra XML number parsing (hydra_loader.cpp toFloat): strtod, then float.
std::vector<float> parseFloats(const std::string& text, const SourceLoc& loc, const std::string& what) {
  std::vector<float> out;
  std::istringstream in(text);
  std::string w;
  while (in >> w) {
    const char* c = w.c_str();
    char* end = nullptr;
    errno = 0;
    double d = std::strtod(c, &end);
    if (end == c || *end != '\0' || !std::isfinite(d) || std::abs(d) > double(std::numeric_limits<float>::max()))
      fail(loc, "bad number '" + w + "' in " + what);
    out.push_back(float(d));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Plugin inputs over a ParamNode

struct Builder;

class NodeReader {
 public:
  NodeReader(Builder& B, const ParamNode& root, SourceLoc loc) : B_(B), root_(root), loc_(std::move(loc)) {}
  SourceLoc locOf(const std::string&) const { return loc_; }
  bool hasPath(const std::string& path) const { return root_.find(path) != nullptr; }
  std::vector<float> values(const ParamNode& n, const std::string& path) const {
    const std::string* v = n.attr("val");
    return v ? parseFloats(*v, loc_, "'" + path + "'") : std::vector<float>{};
  }
  float readFloat(const std::string& path, float def) const {
    const ParamNode* n = root_.find(path);
    if (!n) return def;
    auto v = values(*n, path);
    if (v.empty()) return def;
    if (v.size() != 1) fail(loc_, "'" + path + "' must be one number, got " + std::to_string(v.size()));
    return v[0];
  }
  Vec3 readVec3(const std::string& path, const Vec3& def) const {
    const ParamNode* n = root_.find(path);
    if (!n) return def;
    auto v = values(*n, path);
    if (v.empty()) return def;
    if (v.size() == 1) return Vec3(v[0]);
    if (v.size() == 3 || v.size() == 4) return {v[0], v[1], v[2]};
    fail(loc_, "'" + path + "' must be 1 or 3 numbers, got " + std::to_string(v.size()));
  }
  std::string readAttr(const std::string& path, const std::string& attr, const std::string& def) const {
    const ParamNode* n = root_.find(path);
    if (!n) return def;
    const std::string* a = n->attr(attr);
    return a ? *a : def;
  }
  TextureRef textureRef(const ParamNode& t, float gammaOverride = 0.0f) const;
  bool readTextureRef(const std::string& path, TextureRef& out, float gammaOverride) const {
    const ParamNode* n = root_.find(path);
    if (!n) return false;
    const ParamNode* t = n->name == "texture" ? n : n->child("texture");
    if (!t) return false;
    out = textureRef(*t, gammaOverride);
    return true;
  }
  SpectralParam readSpectral(const std::string& path, const SpectralParam& def, RGBUsage usage) const {
    const ParamNode* n = root_.find(path);
    if (!n) return def;
    const ParamNode* tex = n->child("texture");
    auto v = values(*n, path);
    SpectralParam p;
    if (v.empty() && !tex) return def;
    if (!SpectralParam::fromNumbers(v, usage, p)) {
      fail(loc_, "'" + path + "' must be 1, 3 or 4 numbers, got " + std::to_string(v.size()));
    }
    if (tex) p.setTexture(textureRef(*tex));
    return p;
  }

 protected:
  Builder& B_;
  const ParamNode& root_;
  SourceLoc loc_;
};

struct Builder {
  SceneDescription& d;
  Scene& scene;
  Diagnostics diag;
  std::map<std::pair<int, float>, std::shared_ptr<const Texture>> textures;

  std::shared_ptr<const Texture> texture(int id, float gamma, const SourceLoc& loc) {
    if (id < 0 || size_t(id) >= d.textures.size())
      fail(loc, "texture id " + std::to_string(id) + " is not in the scene's textures (" + std::to_string(d.textures.size()) + ")");
    auto key = std::make_pair(id, gamma);
    auto it = textures.find(key);
    if (it != textures.end()) return it->second;
    const TextureSource& t = d.textures[size_t(id)];
    std::shared_ptr<const Texture> tex = t.file.empty() ? loadImageMemory(t.bytes, t.name, gamma, loc)
                                                        : loadImageOIIO(t.file, gamma, loc);
    textures[key] = tex;
    scene.textures.push_back(tex);
    return tex;
  }
};

TextureRef NodeReader::textureRef(const ParamNode& t, float gammaOverride) const {
  TextureRef r;
  const std::string* id = t.attr("id");
  if (!id) fail(loc_, "<texture> needs attribute 'id'");
  if (const std::string* g = t.attr("input_gamma")) r.inputGamma = parseInputGamma(*g, loc_);
  if (gammaOverride > 0) r.inputGamma = gammaOverride;
  r.texture = B_.texture(std::atoi(id->c_str()), r.inputGamma, loc_);
  if (const std::string* m = t.attr("matrix")) {
    auto v = parseFloats(*m, loc_, "texture matrix");
    if (!r.setMatrix(v))
      fail(loc_, "texture matrix must have 16 (row-major 4x4) or 6 numbers, got " + std::to_string(v.size()));
  }
  auto mode = [&](const char* a) {
    const std::string* s = t.attr(a);
    AddressMode m = AddressMode::Wrap;
    if (s && !parseAddressMode(*s, m)) fail(loc_, std::string(a) + " must be wrap, clamp or mirror, got '" + *s + "'");
    return m;
  };
  r.modeU = mode("addressing_mode_u");
  r.modeV = mode("addressing_mode_v");
  const std::string* alpha = t.attr("input_alpha");
  r.alphaFromRGB = alpha && (*alpha == "rgb" || *alpha == "luminance");
  const std::string* filter = t.attr("filter");
  r.nearest = filter && (*filter == "point" || *filter == "nearest");
  return r;
}

// What MaterialInput and LightInput read alike from a node.
template <class Input>
class NodeInput : public Input, public NodeReader {
 public:
  using NodeReader::NodeReader;
  SourceLoc loc(const std::string& path) const override { return locOf(path); }
  bool has(const std::string& path) const override { return hasPath(path); }
  float getFloat(const std::string& path, float def) override { return readFloat(path, def); }
  Vec3 getVec3(const std::string& path, const Vec3& def) override { return readVec3(path, def); }
  std::string getAttr(const std::string& path, const std::string& attr, const std::string& def) override {
    return readAttr(path, attr, def);
  }
  SpectralParam getSpectral(const std::string& path, const SpectralParam& def, RGBUsage usage) override {
    return readSpectral(path, def, usage);
  }
  void unsupported(const std::string& path, const std::string& kind, const std::string& what) override {
    B_.diag.unsupported(loc_, kind, what);
  }
};

class NodeMaterialInput : public NodeInput<MaterialInput> {
 public:
  NodeMaterialInput(Builder& B, const MaterialDef& m, SourceLoc loc) : NodeInput(B, m.node, std::move(loc)), m_(m) {}
  int id() const override { return m_.id; }
  const std::string& name() const override { return m_.name; }
  using NodeInput::loc;
  SourceLoc loc() const override { return loc_; }
  bool getTexture(const std::string& path, TextureRef& out, float gamma) override { return readTextureRef(path, out, gamma); }
  const Material* getMaterial(const std::string& path) override {
    fail(loc_, "material '" + m_.name + "': references to other materials (" + path + ") are not supported here");
  }

 private:
  const MaterialDef& m_;
};

class NodeLightInput : public NodeInput<LightInput> {
 public:
  NodeLightInput(Builder& B, const LightDef& l, int id, SourceLoc loc, std::vector<Triangle> tris)
      : NodeInput(B, l.node, std::move(loc)), l_(l), id_(id), tris_(std::move(tris)) {}
  int id() const override { return id_; }
  const std::string& name() const override { return l_.name; }
  std::shared_ptr<const Texture> getTexture(const std::string& path) override {
    TextureRef t;
    return readTextureRef(path, t, 0.0f) ? t.texture : nullptr;
  }
  const Mat4& matrix() const override { return l_.matrix; }
  std::vector<Triangle> meshTriangles() const override { return tris_; }
  std::string resolvePath(const std::string& loc) const override { return loc; }
  std::string readFile(const std::string& loc) const override {
    fail(loc_, "light '" + l_.name + "': file references (" + loc + ") are not supported here");
  }

 private:
  const LightDef& l_;
  int id_;
  std::vector<Triangle> tris_;
};

// World-space triangles of the instances tied to light li (as hydra_loader.cpp buildLights).
std::vector<Triangle> lightTriangles(Scene& scene, int li) {
  std::vector<Triangle> tris;
  for (Instance& inst : scene.instances) {
    if (inst.light != li) continue;
    inst.lightTriangleOffset = int(tris.size());
    appendWorldTriangles(scene.meshes[size_t(inst.mesh)], inst.matrix, tris);
  }
  return tris;
}

}  // namespace

std::unique_ptr<Scene> buildScene(SceneDescription desc, const std::string& dir) {
  auto scene = std::make_unique<Scene>();
  scene->path = desc.path;
  scene->dir = dir;
  Builder B{desc, *scene, Diagnostics(desc.strict), {}};
  const SourceLoc fileLoc{desc.path, 0};

  scene->meshes = std::move(desc.meshes);
  // As a .vsgf round trip does (bit identity with converted scenes): normals repaired, and
  // texture coordinates always present (zeros where the source has none).
  for (Mesh& m : scene->meshes) {
    repairNormals(m);
    if (m.texcoords.empty()) m.texcoords.assign(m.positions.size(), Vec2{});
  }
  // Materials: ids in order (materialIndexById is a sorted map in the Hydra loader too).
  std::vector<size_t> order(desc.materials.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return desc.materials[a].id < desc.materials[b].id; });
  const auto& mreg = MaterialRegistry::instance();
  for (size_t k = 0; k < order.size(); ++k) {
    const MaterialDef& m = desc.materials[order[k]];
    if (!scene->materialIndexById.emplace(m.id, int(k)).second)
      fail(fileLoc, "duplicate material id " + std::to_string(m.id));
    scene->materialNames.push_back(m.name);
  }
  for (size_t k = 0; k < order.size(); ++k) {
    const MaterialDef& m = desc.materials[order[k]];
    const SourceLoc loc{desc.path + " (material '" + m.name + "')", 0};
    if (!mreg.has(m.type))
      fail(loc, "unsupported material type '" + m.type + "'; registered material types: " + joinNames(mreg.names()));
    NodeMaterialInput in(B, m, loc);
    scene->materials.push_back(mreg.create("material", m.type, loc, in));
  }
  for (const Instance& inst : desc.instances) {
    if (inst.mesh < 0 || size_t(inst.mesh) >= scene->meshes.size()) fail(fileLoc, "instance of a missing mesh");
    for (uint32_t id : scene->meshes[size_t(inst.mesh)].materialIds)
      if (id != 0xFFFFFFFFu && !scene->materialIndexById.count(int(id)))
        fail(fileLoc, "mesh '" + scene->meshes[size_t(inst.mesh)].name + "' uses material id " + std::to_string(id) +
                          " which is not defined");
  }
  scene->instances = std::move(desc.instances);

  const auto& lreg = LightRegistry::instance();
  for (size_t li = 0; li < desc.lights.size(); ++li) {
    const LightDef& L = desc.lights[li];
    const SourceLoc loc{desc.path + " (light '" + L.name + "')", 0};
    if (!lreg.has(L.type))
      fail(loc, "unsupported light type '" + L.type + "'; registered light types: " + joinNames(lreg.names()));
    NodeLightInput in(B, L, int(li), loc, lightTriangles(*scene, int(li)));
    auto light = lreg.create("light", L.type, loc, in);
    light->setVisible(L.visible);
    scene->lights.push_back(std::move(light));
  }

  scene->warnings = desc.warnings;
  for (const Warning& w : B.diag.warnings()) scene->warnings.push_back(w);
  scene->camera = desc.camera;
  scene->camera.lensRadius = 0;
  scene->camera.focalDistance = length(scene->camera.lookAt - scene->camera.position);
  scene->settings = desc.settings;
  scene->integrator = desc.integrator;

  // Scene bounds for directional and environment lights (as the Hydra loader computes them).
  std::vector<SourceLoc> lightLocs;
  for (const LightDef& L : desc.lights) lightLocs.push_back({desc.path + " (light '" + L.name + "')", 0});
  preprocessLightsWithBounds(*scene, fileLoc, lightLocs);
  return scene;
}

// ---------------------------------------------------------------------------------------------
// Writer

namespace {

void writeParams(pugi::xml_node x, const ParamNode& n) {
  for (const auto& [k, v] : n.attrs) x.append_attribute(k.c_str()) = v.c_str();
  for (const auto& c : n.children) writeParams(x.append_child(c.name.c_str()), c);
}

std::string matrixText(const Mat4& m) { return formatFloats(m.m, 16); }

std::string safeName(const std::string& s) {
  std::string r;
  for (char c : s) r += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  return r.empty() ? std::string("x") : r;
}

}  // namespace

std::string writeHydraScene(const SceneDescription& d, const std::string& outDir) {
  std::error_code ec;
  fs::create_directories(fs::path(outDir) / "meshes", ec);
  if (ec) fail("cannot create folder '" + (fs::path(outDir) / "meshes").string() + "': " + ec.message());
  if (!d.textures.empty()) fs::create_directories(fs::path(outDir) / "textures", ec);
  if (ec) fail("cannot create folder '" + (fs::path(outDir) / "textures").string() + "': " + ec.message());

  // Every file of the scene is written to a temporary next to its target and all are committed
  // together at the end, or none (output_files.h).
  OutputFiles files;
  pugi::xml_document doc;
  doc.append_child(pugi::node_comment)
      .set_value((" Hydra XML written by hydra-fourier convert from " + fs::path(d.path).filename().string() + " ").c_str());
  pugi::xml_node tl = doc.append_child("textures_lib");
  for (size_t i = 0; i < d.textures.size(); ++i) {
    const TextureSource& t = d.textures[i];
    std::string rel = "textures/" + std::to_string(i) + "_" + safeName(t.name);
    if (t.file.empty()) {
      files.addBytes((fs::path(outDir) / rel).string(), t.bytes);
    } else {
      files.addWith((fs::path(outDir) / rel).string(), [&](const std::string& tmp) {
        std::error_code cec;
        fs::copy_file(t.file, tmp, fs::copy_options::overwrite_existing, cec);
        if (cec) fail("cannot copy texture '" + t.file + "' to '" + (fs::path(outDir) / rel).string() + "': " + cec.message());
      });
    }
    pugi::xml_node x = tl.append_child("texture");
    x.append_attribute("id") = int(i);
    x.append_attribute("name") = t.name.c_str();
    x.append_attribute("loc") = rel.c_str();
  }
  pugi::xml_node ml = doc.append_child("materials_lib");
  for (const MaterialDef& m : d.materials) {
    pugi::xml_node x = ml.append_child("material");
    x.append_attribute("id") = m.id;
    x.append_attribute("name") = m.name.c_str();
    x.append_attribute("type") = m.type.c_str();
    writeParams(x, m.node);
  }
  pugi::xml_node gl = doc.append_child("geometry_lib");
  for (size_t i = 0; i < d.meshes.size(); ++i) {
    const Mesh& m = d.meshes[i];
    std::string rel = "meshes/" + std::to_string(i) + ".vsgf";
    const std::string vsgf = writeVsgf(m);
    files.addBytes((fs::path(outDir) / rel).string(), vsgf);
    pugi::xml_node x = gl.append_child("mesh");
    x.append_attribute("id") = int(i);
    x.append_attribute("name") = m.name.c_str();
    x.append_attribute("type") = "vsgf";
    x.append_attribute("bytesize") = (unsigned long long)vsgf.size();
    x.append_attribute("loc") = rel.c_str();
    x.append_attribute("vertNum") = (unsigned long long)m.positions.size();
    x.append_attribute("triNum") = (unsigned long long)m.triangleCount();
  }
  pugi::xml_node ll = doc.append_child("lights_lib");
  for (size_t i = 0; i < d.lights.size(); ++i) {
    const LightDef& L = d.lights[i];
    pugi::xml_node x = ll.append_child("light");
    x.append_attribute("id") = int(i);
    x.append_attribute("name") = L.name.c_str();
    x.append_attribute("type") = L.type.c_str();
    if (!L.visible) x.append_attribute("visible") = "0";
    writeParams(x, L.node);
  }
  pugi::xml_node cl = doc.append_child("cam_lib");
  {
    const Camera& c = d.camera;
    pugi::xml_node x = cl.append_child("camera");
    x.append_attribute("id") = 0;
    x.append_attribute("name") = "camera";
    x.append_attribute("type") = "uvn";
    auto put = [&](const char* n, const std::string& v) { x.append_child(n).text() = v.c_str(); };
    const float p[3] = {c.position.x, c.position.y, c.position.z}, l[3] = {c.lookAt.x, c.lookAt.y, c.lookAt.z},
                u[3] = {c.up.x, c.up.y, c.up.z};
    put("fov", formatFloat(c.fovY));
    put("nearClipPlane", formatFloat(c.nearClip));
    put("farClipPlane", formatFloat(c.farClip));
    put("position", formatFloats(p, 3));
    put("look_at", formatFloats(l, 3));
    put("up", formatFloats(u, 3));
    put("exposure_mult", formatFloat(c.exposure));
  }
  pugi::xml_node rl = doc.append_child("render_lib");
  {
    const RenderSettings& s = d.settings;
    pugi::xml_node x = rl.append_child("render_settings");
    x.append_attribute("type") = "HydraModern";
    x.append_attribute("id") = 0;
    auto put = [&](const char* n, int v) { x.append_child(n).text() = v; };
    put("width", s.width);
    put("height", s.height);
    put("trace_depth", s.traceDepth);
    put("diff_trace_depth", s.diffTraceDepth);
    put("maxRaysPerPixel", s.spp);
    pugi::xml_node in = x.append_child("integrator");
    in.append_attribute("type") = d.integrator.type.c_str();
    for (const auto& n : d.integrator.params.names())
      in.append_child(n.c_str()).append_attribute("val") = d.integrator.params.getString(n, "").c_str();
  }
  pugi::xml_node sc = doc.append_child("scenes").append_child("scene");
  sc.append_attribute("id") = 0;
  sc.append_attribute("name") = "scene";
  for (size_t i = 0; i < d.lights.size(); ++i) {
    pugi::xml_node x = sc.append_child("instance_light");
    x.append_attribute("id") = int(i);
    x.append_attribute("light_id") = int(i);
    x.append_attribute("matrix") = matrixText(d.lights[i].matrix).c_str();
  }
  for (size_t i = 0; i < d.instances.size(); ++i) {
    const Instance& inst = d.instances[i];
    pugi::xml_node x = sc.append_child("instance");
    x.append_attribute("id") = int(i);
    x.append_attribute("mesh_id") = inst.mesh;
    x.append_attribute("matrix") = matrixText(inst.matrix).c_str();
    if (inst.light >= 0) {
      x.append_attribute("light_id") = inst.light;
      x.append_attribute("linst_id") = inst.light;
    }
  }
  const std::string xmlPath = (fs::path(outDir) / "scene.xml").string();
  std::ostringstream xml;
  doc.save(xml, "  ");
  files.addBytes(xmlPath, xml.str());
  files.commit();
  return xmlPath;
}

}  // namespace hf
