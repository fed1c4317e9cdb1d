// Hydra XML scene loader. Structure: parse the XML once (as a fragment: top-level siblings with no
// root element, or inside a <root> wrapper), index every library by id, then build in dependency
// order: spectra, meshes, scene instances, the materials the instances use (plugins; referenced
// materials on demand), lights (plugins, one per instance_light), camera, render settings.
// Textures are read when a material or light first references them. Library entries that nothing
// references (textures, procedural textures, materials) are skipped without loading them; a
// recognised feature that is not implemented is a located warning (diagnostics.h).
#include "hydra_loader.h"

#include <pugixml.hpp>

#include "scene_io/param_node.h"
#include "scene_io/scene_description.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <unistd.h>

#include "hydra_core/shading/procedural_texture.h"
#include "hydra_core/geometry/scene_bounds.h"
#include "hydra_core/shading/spectral_texture.h"
#include "vsgf.h"
#include "scene_io/hydra/spectrum_files.h"
#include "scene_io/image/spectral_texture_files.h"
#include "scene_io/image/texture_files.h"

namespace hf {

namespace fs = std::filesystem;

std::string readFileBytes(const std::string& path, const LoadOptions& opt, const SourceLoc& loc) {
  if (opt.readFile) {
    if (auto b = opt.readFile(path)) return *b;
  }
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(loc, "'" + path + "' is a folder, not a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(loc, "cannot open '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) fail(loc, "cannot read '" + path + "'");
  return ss.str();
}

namespace {

// ---------------------------------------------------------------------------------------------
// Numbers

std::vector<std::string> splitWs(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

float toFloat(const std::string& w, const SourceLoc& loc, const std::string& what) {
  const char* c = w.c_str();
  char* end = nullptr;
  errno = 0;
  double d = std::strtod(c, &end);
  if (end == c || *end != '\0') fail(loc, "bad number '" + w + "' in " + what);
  if (!std::isfinite(d)) fail(loc, "non-finite number '" + w + "' in " + what);
  if (std::abs(d) > double(std::numeric_limits<float>::max()))
    fail(loc, "number '" + w + "' in " + what + " is out of the float range");
  return float(d);  // tiny values underflow to denormals or 0, which is fine
}

std::vector<float> toFloats(const std::string& s, const SourceLoc& loc, const std::string& what) {
  std::vector<float> v;
  for (const auto& w : splitWs(s)) v.push_back(toFloat(w, loc, what));
  return v;
}

long toInt(const std::string& s0, const SourceLoc& loc, const std::string& what) {
  std::string s = s0;
  s.erase(0, s.find_first_not_of(" \t\r\n"));
  s.erase(s.find_last_not_of(" \t\r\n") + 1);
  const char* c = s.c_str();
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(c, &end, 10);
  if (end == c || *end != '\0' || errno == ERANGE) {
    // Accept integral floats ("2.0", "1e3") as some exporters write them.
    double d = std::strtod(c, &end);
    if (end != c && *end == '\0' && std::isfinite(d) && d == std::floor(d) && std::abs(d) < 2e9) return long(d);
    fail(loc, "bad integer '" + s0 + "' in " + what);
  }
  if (v > std::numeric_limits<int>::max() || v < std::numeric_limits<int>::min())
    fail(loc, "integer '" + s0 + "' in " + what + " is out of range");
  return v;
}

bool isBlank(const char* s) {
  for (; *s; ++s)
    if (!std::isspace(static_cast<unsigned char>(*s))) return false;
  return true;
}

// ---------------------------------------------------------------------------------------------
// The XML document with line numbers

struct XmlDoc {
  std::string file;
  std::string bytes;
  ParamNode root;     // the document as located nodes (scene_io/param_node.h)
  ParamNodeView top;  // the node whose children are the libraries
  SourceLoc loc(const ParamNodeView& n) const { return SourceLoc{file, n ? n.line() : 0}; }
};

const std::set<std::string> kLibs = {"textures_lib", "materials_lib", "geometry_lib", "lights_lib",
                                     "spectra_lib",  "cam_lib",       "render_lib",   "scenes"};

// One XML element and its element children as located nodes; the character data is that of the
// first text (or CDATA) child, as pugixml's child_value() gives it. Comments and processing
// instructions are dropped.
void toParamNode(const pugi::xml_node& x, ParamNode& out, const std::vector<size_t>& lineStarts) {
  out.name = x.name();
  const ptrdiff_t off = x.offset_debug();
  out.line = off < 0 ? 0 : int(std::upper_bound(lineStarts.begin(), lineStarts.end(), size_t(off)) - lineStarts.begin());
  for (pugi::xml_attribute a : x.attributes()) out.attrs.emplace_back(a.name(), a.value());
  out.text = x.child_value();
  for (pugi::xml_node c : x.children())
    if (c.type() == pugi::node_element) toParamNode(c, out.children.emplace_back(), lineStarts);
}

void parseXml(XmlDoc& x) {
  std::vector<size_t> lineStarts{0};
  for (size_t i = 0; i < x.bytes.size(); ++i)
    if (x.bytes[i] == '\n') lineStarts.push_back(i + 1);
  pugi::xml_document doc;
  pugi::xml_parse_result r =
      doc.load_buffer(x.bytes.data(), x.bytes.size(), pugi::parse_default | pugi::parse_fragment);
  if (!r) {
    const int line = int(std::upper_bound(lineStarts.begin(), lineStarts.end(), size_t(std::max<ptrdiff_t>(r.offset, 0))) -
                         lineStarts.begin());
    fail(SourceLoc{x.file, r.offset < 0 ? 0 : line}, std::string("malformed XML: ") + r.description());
  }
  for (pugi::xml_node c : doc.children())
    if (c.type() == pugi::node_element) toParamNode(c, x.root.children.emplace_back(), lineStarts);
  linkParents(x.root);
  x.top = &x.root;
  bool anyLib = false;
  for (const ParamNode& n : x.root.children)
    if (kLibs.count(n.name)) anyLib = true;
  if (!anyLib && x.root.children.size() == 1) x.top = &x.root.children[0];  // <root> (or any single wrapper element)
}

// ---------------------------------------------------------------------------------------------
// Loader state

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
  XmlDoc x;
  // A description built in memory (buildHydraDocument): geometry_lib mesh i and textures_lib entry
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

// ---------------------------------------------------------------------------------------------
// ElementReader

ParamNodeView ElementReader::find(const std::string& path) const {
  ParamNodeView n = root_;
  if (path.empty()) return n;
  size_t s = 0;
  while (s <= path.size()) {
    size_t e = path.find('/', s);
    if (e == std::string::npos) e = path.size();
    // A segment "name[k]" is the k-th (0-based) child element called name (repeated elements such
    // as thin_film's <layers><layer/><layer/></layers>); plain "name" is the first one.
    std::string seg = path.substr(s, e - s);
    size_t br = seg.find('[');
    if (br != std::string::npos && seg.back() == ']') {
      int k = std::atoi(seg.c_str() + br + 1);
      std::string nm = seg.substr(0, br);
      n = n.child(nm, k);
    } else {
      n = n.child(seg.c_str());
    }
    if (!n) return n;
    s = e + 1;
  }
  return n;
}

void ElementReader::markUsed(ParamNodeView n) {
  for (; n && n != root_; n = n.parent()) used_.insert(n.key());
}
void ElementReader::markSubtree(ParamNodeView n) {
  used_.insert(n.key());
  for (auto c : n.children()) markSubtree(c);
}

SourceLoc ElementReader::locOf(const std::string& path) const {
  ParamNodeView n = find(path);
  return L_.x.loc(n ? n : root_);
}

std::vector<float> ElementReader::values(ParamNodeView n, const std::string& path) {
  ParamAttrView v = n.attribute("val");
  readAttrs_[n.key()].insert("val");
  valueNodes_.insert(n.key());
  // No value at all, but an attribute that is a near miss of 'val' (<reflectance vall="0.8"/>): an
  // error, since the value would otherwise silently be the default.
  if (!v && isBlank(n.text()) && !n.child("spectrum") && !n.child("texture"))
    for (ParamAttrView a : n.attributes())
      if (nearestName(a.name(), std::vector<std::string>{"val"}) == "val")
        fail(L_.x.loc(n), "'" + path + "' has no value: attribute '" + a.name() + "' is not read (did you mean 'val'?)");
  const char* s = v ? v.value() : n.text();
  return toFloats(s, L_.x.loc(n), "'" + path + "'");
}

float ElementReader::readFloat(const std::string& path, float def) {
  read_.push_back(path);
  ParamNodeView n = find(path);
  if (!n) return def;
  markUsed(n);
  auto v = values(n, path);
  if (v.empty()) return def;
  if (v.size() != 1)
    fail(L_.x.loc(n), "'" + path + "' must be one number, got " + std::to_string(v.size()));
  return v[0];
}

Vec3 ElementReader::readVec3(const std::string& path, const Vec3& def) {
  read_.push_back(path);
  ParamNodeView n = find(path);
  if (!n) return def;
  markUsed(n);
  auto v = values(n, path);
  if (v.empty()) return def;
  if (v.size() == 1) return Vec3(v[0]);
  if (v.size() == 3 || v.size() == 4) return {v[0], v[1], v[2]};
  fail(L_.x.loc(n), "'" + path + "' must be 1 or 3 numbers, got " + std::to_string(v.size()));
}

std::string ElementReader::readAttr(const std::string& path, const std::string& attr, const std::string& def) {
  read_.push_back(path.empty() ? "@" + attr : path + "@" + attr);
  ParamNodeView n = find(path);
  if (!n) return def;
  markUsed(n);
  if (n != root_) attrStyle_.insert(n.key());
  readAttrs_[n.key()].insert(attr);
  ParamAttrView a = n.attribute(attr.c_str());
  return a ? std::string(a.value()) : def;
}

TextureRef ElementReader::textureRef(ParamNodeView t, float gammaOverride) {
  SourceLoc loc = L_.x.loc(t);
  // Every attribute of a texref is read: a misspelt one is an error, not a silent default.
  static const std::vector<std::string> kTexrefAttributes = {"id",          "type",        "matrix",
                                                             "addressing_mode_u", "addressing_mode_v",
                                                             "input_gamma", "input_alpha", "filter"};
  for (ParamAttrView a : t.attributes())
    if (std::find(kTexrefAttributes.begin(), kTexrefAttributes.end(), a.name()) == kTexrefAttributes.end())
      fail(loc, "unknown attribute '" + std::string(a.name()) + "' of <texture>; it reads: " + joinNames(kTexrefAttributes));
  TextureRef r;
  int id = L_.intAttr(t, "id", " (a texture id of textures_lib)");
  if (L_.textureEntry(id, loc).procedural) return L_.proceduralRef(id, t);
  if (ParamAttrView g = t.attribute("input_gamma")) r.inputGamma = parseInputGamma(g.value(), loc);
  if (gammaOverride > 0) r.inputGamma = gammaOverride;
  if (gammaOverride < 0 && !t.attribute("input_gamma")) r.inputGamma = 1.0f;  // data maps: linear by default
  r.texture = L_.texture(id, r.inputGamma, loc);
  r.spectral = L_.textures.at(id).spectral;
  if (ParamAttrView m = t.attribute("matrix")) {
    auto v = toFloats(m.value(), loc, "texture matrix");
    if (!r.setMatrix(v))
      fail(loc, "texture matrix must have 16 (row-major 4x4) or 6 numbers, got " + std::to_string(v.size()));
  }
  auto mode = [&](const char* a) {
    const std::string s = t.attribute(a).as_string("wrap");
    AddressMode m;
    if (!parseAddressMode(s, m)) fail(loc, std::string(a) + " must be wrap, clamp or mirror, got '" + s + "'");
    return m;
  };
  r.modeU = mode("addressing_mode_u");
  r.modeV = mode("addressing_mode_v");
  std::string alpha = t.attribute("input_alpha").as_string("alpha");
  if (alpha != "alpha" && alpha != "rgb" && alpha != "luminance" && !alpha.empty())
    fail(loc, "input_alpha must be alpha, rgb or luminance, got '" + alpha + "'");
  r.alphaFromRGB = (alpha == "rgb" || alpha == "luminance");
  // filter (HydraCore2): "point" / "nearest" = the nearest texel; anything else reads bilinearly
  const std::string filter = t.attribute("filter").as_string("bilinear");
  if (filter != "point" && filter != "nearest" && filter != "bilinear" && filter != "linear" && !filter.empty())
    fail(loc, "filter must be point, nearest, bilinear or linear, got '" + filter + "'");
  r.nearest = (filter == "point" || filter == "nearest");
  return r;
}

SpectralParam ElementReader::readSpectral(const std::string& path, const SpectralParam& def, RGBUsage usage) {
  read_.push_back(path);
  ParamNodeView n = find(path);
  if (!n) return def;
  markUsed(n);
  ParamNodeView spec = n.child("spectrum");
  ParamNodeView tex = n.child("texture");
  auto v = values(n, path);
  SpectralParam p;
  if (spec) {
    markSubtree(spec);
    // The spectrum replaces the value (HydraCore3's spectral mode); the val is only the RGB stand-in
    // of RGB-mode renderers and is not used here.
    p = SpectralParam::spectrum(L_.spectrum(L_.intAttr(spec, "id", " (a spectrum id of spectra_lib)"), L_.x.loc(spec)), 1.0f, usage);
  } else if (v.empty() && !tex) {
    return def;
  } else if (!SpectralParam::fromNumbers(v, usage, p)) {
    fail(L_.x.loc(n), "'" + path + "' must be 1, 3 or 4 numbers, got " + std::to_string(v.size()));
  }
  if (tex) {
    markSubtree(tex);
    p.setTexture(textureRef(tex));
  }
  return p;
}

std::shared_ptr<const Texture> ElementReader::readTexture(const std::string& path) {
  TextureRef t;
  return readTextureRef(path, t, 0.0f) ? t.texture : nullptr;
}

bool ElementReader::readTextureRef(const std::string& path, TextureRef& out, float gammaOverride) {
  read_.push_back(path + "/texture");
  ParamNodeView n = find(path);
  if (!n) return false;
  markUsed(n);
  // <texture .../> itself, an element that is itself a texref (HydraCore2's
  // <anisotropy><texture_rot id type="texref"/>), or the <texture> child of a parameter.
  const bool isRef = n.name() == std::string("texture") ||
                     (n.attribute("id") && std::string(n.attribute("type").value()).rfind("texref", 0) == 0);
  ParamNodeView t = isRef ? n : n.child("texture");
  if (!t) return false;
  markSubtree(t);
  out = textureRef(t, gammaOverride);
  return true;
}

void ElementReader::finish(const std::string& what, const std::vector<std::string>& rootAttrs) const {
  // Depth-first: report the first (outermost) unread element.
  std::vector<std::pair<ParamNodeView, std::string>> stack;
  {
    const auto cs = root_.children();
    for (auto c = cs.rbegin(); c != cs.rend(); ++c) stack.push_back({*c, c->name()});
  }
  while (!stack.empty()) {
    auto [n, path] = stack.back();
    stack.pop_back();
    if (!used_.count(n.key())) {
      std::set<std::string> r(read_.begin(), read_.end());
      fail(L_.x.loc(n), "unknown parameter '" + path + "' in " + what + "; it reads: " +
                            (r.empty() ? std::string("(nothing)") : joinNames(r)));
    }
    if (attrStyle_.count(n.key())) {
      const auto& ra = readAttrs_.at(n.key());
      for (auto a : n.attributes())
        if (!ra.count(a.name()))
          fail(L_.x.loc(n), "unknown attribute '" + std::string(a.name()) + "' of <" + path + "> in " + what +
                                "; it reads: " + joinNames(ra));
    }
    const auto cs = n.children();
    for (auto c = cs.rbegin(); c != cs.rend(); ++c) stack.push_back({*c, path + "/" + c->name()});
  }
  // Attributes nothing read: of the root element, and of the value elements.
  auto check = [&](ParamNodeView n, const std::string& elem, std::vector<std::string> known) {
    if (auto it = readAttrs_.find(n.key()); it != readAttrs_.end())
      known.insert(known.end(), it->second.begin(), it->second.end());
    L_.checkAttributes(n, known, {}, elem, " in " + what);
  };
  if (!rootAttrs.empty()) check(root_, root_.name(), rootAttrs);
  std::vector<std::pair<ParamNodeView, std::string>> all;
  for (auto c : root_.children()) all.push_back({c, c.name()});
  for (size_t i = 0; i < all.size(); ++i) {
    auto [n, path] = all[i];
    if (valueNodes_.count(n.key()) && !attrStyle_.count(n.key())) check(n, path, {});
    for (auto c : n.children()) all.push_back({c, path + "/" + c.name()});
  }
}

// ---------------------------------------------------------------------------------------------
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

// ---------------------------------------------------------------------------------------------
// Libraries

void Loader::loadSpectra() {
  for (auto& [id, n] : spectrumNodes) {
    checkAttributes(n, {"id", "name", "loc", "value", "type"}, {"loc", "value"});
    SourceLoc loc = x.loc(n);
    std::shared_ptr<TabulatedSpectrum> s;
    ParamAttrView val = n.attribute("value");
    ParamAttrView locA = n.attribute("loc");
    if (val) {
      auto v = toFloats(val.value(), loc, "spectrum value");
      if (v.size() < 2 || v.size() % 2) fail(loc, "spectrum value must be 'lambda value' pairs, got " + std::to_string(v.size()) + " numbers");
      std::vector<float> l, y;
      for (size_t i = 0; i < v.size(); i += 2) l.push_back(v[i]), y.push_back(v[i + 1]);
      s = std::make_shared<TabulatedSpectrum>(l, y, loc);  // its errors name loc already
    } else if (locA && !isBlank(locA.value())) {
      std::string path = resolve(locA.value());
      std::string bytes;
      if (inVfs(path, &bytes)) {
        s = std::make_shared<TabulatedSpectrum>(parseSpd(bytes, path));  // the one .spd parser (spectrum.h)
      } else {
        // "file.csv:column" names a column; the file is what precedes the last ':' after the last '/'.
        std::string file = path;
        size_t colon = path.rfind(':'), slash = path.rfind('/');
        if (colon != std::string::npos && (slash == std::string::npos || colon > slash) && !existsOnDisk(path))
          file = path.substr(0, colon);
        if (!existsOnDisk(file)) fail(loc, "spectrum file '" + file + "' not found");
        s = std::make_shared<TabulatedSpectrum>(loadSpectrumFile(path));
      }
    } else {
      fail(loc, "<spectrum> needs a 'loc' (file) or 'value' (\"lambda v lambda v ...\") attribute");
    }
    s->name = n.attribute("name").value();
    spectra[id] = s;
    scene->spectra.push_back(s);
  }
}

TexEntry& Loader::textureEntry(int id, const SourceLoc& where) {
  auto it = textures.find(id);
  if (it == textures.end())
    fail(where, "texture id " + std::to_string(id) + " is not in textures_lib" +
                    (textures.empty() ? std::string(" (no textures defined)") : ""));
  return it->second;
}

// First reference to an image entry: spectral_bands folders are loaded, a multispectral EXR
// (S0.<λ>nm channels) is recognised as spectral whether or not type="spectral" says so.
void Loader::prepareTexture(int id, TexEntry& e) {
  if (e.prepared) return;
  e.prepared = true;
  ParamNodeView n = e.node;
  // A used entry's attributes (unused entries are never looked at): HydraAPI's own chunk attributes
  // are read and ignored, anything else warns with the nearest name.
  checkAttributes(n, {"id", "name", "loc", "path", "offset", "bytesize", "width", "height", "dl", "type", "channels",
                      "input_gamma"});
  const std::string type = n.attribute("type").value();
  std::string loc = n.attribute("loc").value();
  if (isBlank(loc.c_str())) loc = n.attribute("path").value();
  if (type == "spectral_bands") {
    // docs/textures.md: loc = a folder of per-band images named by wavelength, or
    // <band lambda="..." loc="..."/> children (relative to loc when given, else to the scene).
    const std::string dirPath = isBlank(loc.c_str()) ? std::string() : resolve(loc);
    std::vector<SpectralBandFile> files;
    bool anyBand = false;
    for (auto b : n.children("band")) {
      anyBand = true;
      checkAttributes(b, {"lambda", "loc"}, {"lambda", "loc"});
      std::string bl = b.attribute("loc").value();
      if (isBlank(bl.c_str())) fail(x.loc(b), "<band> needs a 'loc' attribute (an image file)");
      if (!b.attribute("lambda")) fail(x.loc(b), "<band> needs a 'lambda' attribute (nm)");
      const float l = toFloat(b.attribute("lambda").value(), x.loc(b), "band lambda");
      fs::path bp(bl);
      files.push_back({l, bp.is_absolute() || dirPath.empty() ? resolve(bl) : (fs::path(dirPath) / bp).lexically_normal().string()});
    }
    if (!anyBand) {
      if (dirPath.empty()) fail(x.loc(n), "spectral_bands <texture> needs a 'loc' folder or <band lambda loc/> children");
      files = listSpectralBandFolder(dirPath, x.loc(n));
    }
    float gamma = 1.0f;
    if (ParamAttrView g = n.attribute("input_gamma")) gamma = toFloat(g.value(), x.loc(n), "input_gamma");
    const std::string name = isBlank(n.attribute("name").value()) ? (dirPath.empty() ? "spectral_bands " + std::to_string(id) : dirPath)
                                                                  : std::string(n.attribute("name").value());
    e.path = dirPath;
    e.spectral = loadSpectralBands(std::move(files), gamma, name, x.loc(n));
    return;
  }
  std::string ext = fs::path(e.path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  const bool onDisk = !inVfs(e.path, nullptr) && existsOnDisk(e.path);
  if (type == "spectral" || (ext == ".exr" && onDisk && hasSpectralChannels(e.path))) {
    if (!onDisk) fail(x.loc(n), "spectral texture file '" + e.path + "' not found (spectral textures are read from disk)");
    e.spectral = loadSpectralEXR(e.path, x.loc(n));
  }
}

std::shared_ptr<const Texture> Loader::texture(int id, float gamma, const SourceLoc& where) {
  TexEntry& e = textureEntry(id, where);
  if (e.procedural) fail(where, "texture id " + std::to_string(id) + " is a procedural texture (type=\"proc\"); it cannot be used here");
  prepareTexture(id, e);
  auto g = e.byGamma.find(gamma);
  if (g != e.byGamma.end()) return g->second;
  if (e.spectral) {
    // A spectral texture's RGB form is its precomputed linear-sRGB image (input_gamma does not apply).
    if (e.byGamma.empty()) scene->textures.push_back(e.spectral->rgbImage());
    e.byGamma[gamma] = e.spectral->rgbImage();
    return e.spectral->rgbImage();
  }
  SourceLoc loc = x.loc(e.node);
  if (mem && id >= 0 && size_t(id) < mem->textures.size()) {
    const TextureSource& src = mem->textures[size_t(id)];
    std::shared_ptr<const Texture> t = src.file.empty() ? loadImageMemory(src.bytes, src.name, gamma, loc)
                                                        : loadImageOIIO(src.file, gamma, loc);
    e.byGamma[gamma] = t;
    scene->textures.push_back(t);
    return t;
  }
  std::string ext = fs::path(e.path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  std::string bytes;
  bool vfs = inVfs(e.path, &bytes);
  if (!vfs && !existsOnDisk(e.path)) fail(loc, "texture file '" + e.path + "' not found");
  std::shared_ptr<const Texture> t;
  const int offset = intAttrOr(e.node, "offset", 8);
  if (ext == ".image4f") {
    // HDR texels are linear: input_gamma does not apply (as HydraCore2 reads HDR textures).
    if (!vfs) bytes = read(e.path, loc);
    t = parseImage4f(bytes, e.path, loc);
  } else if (ext == ".image4ub" && !vfs && offset == 8) {
    t = loadImage4ub(e.path, gamma, loc);
  } else if (ext == ".image4ub") {
    if (!vfs) bytes = read(e.path, loc);
    int32_t hw[2] = {0, 0};
    if (bytes.size() >= 8) std::memcpy(hw, bytes.data(), 8);
    int w = intAttrOr(e.node, "width", hw[0]), h = intAttrOr(e.node, "height", hw[1]);
    if (w <= 0 || h <= 0 || offset < 0 || size_t(offset) + size_t(w) * h * 4 > bytes.size())
      fail(loc, "texture '" + e.path + "': " + std::to_string(w) + "x" + std::to_string(h) +
                    " RGBA8 texels at offset " + std::to_string(offset) + " exceed the file (" +
                    std::to_string(bytes.size()) + " bytes)");
    std::vector<Vec4> tex(size_t(w) * h);
    const unsigned char* p = reinterpret_cast<const unsigned char*>(bytes.data()) + offset;
    for (size_t i = 0; i < tex.size(); ++i) {
      auto dec = [&](unsigned char c) { return decodeGamma(c / 255.0f, gamma); };
      tex[i] = {dec(p[4 * i]), dec(p[4 * i + 1]), dec(p[4 * i + 2]), p[4 * i + 3] / 255.0f};
    }
    t = std::make_shared<Texture>(w, h, std::move(tex), e.node.attribute("name").value());
  } else if (vfs) {
    // OpenImageIO reads files only: spill the virtual file to a temporary one.
    fs::path tmp = fs::temp_directory_path() / ("hf-vfs-" + std::to_string(::getpid()) + "-" + std::to_string(id) + ext);
    { std::ofstream o(tmp, std::ios::binary); o.write(bytes.data(), std::streamsize(bytes.size())); }
    try {
      t = loadImageOIIO(tmp.string(), gamma, loc);
    } catch (...) {
      fs::remove(tmp);
      throw;
    }
    fs::remove(tmp);
  } else {
    t = loadImageOIIO(e.path, gamma, loc);
  }
  e.byGamma[gamma] = t;
  scene->textures.push_back(t);
  return t;
}

// One <texture type="texref_proc"> reference: its <arg id name type size val/> children and other
// elements (<ao …/>), as a ProceduralInput (procedural_texture.h).
class ProceduralInputImpl : public ProceduralInput {
 public:
  ProceduralInputImpl(Loader& L, ParamNodeView ref, std::string file, uint64_t streamKey)
      : L_(L), ref_(ref), file_(std::move(file)), streamKey_(streamKey) {
    for (auto a : ref.children("arg")) {
      std::string nm = a.attribute("name").value();
      if (nm.empty()) fail(L_.x.loc(a), "procedural texture argument <arg> needs a 'name' attribute");
      if (!args_.emplace(nm, a).second) fail(L_.x.loc(a), "procedural texture argument '" + nm + "' given twice");
    }
  }
  const std::string& file() const override { return file_; }
  SourceLoc loc() const override { return L_.x.loc(ref_); }
  bool has(const std::string& arg) const override { return args_.count(arg) != 0; }
  std::vector<float> getFloats(const std::string& arg, const std::vector<float>& def) override {
    auto it = args_.find(arg);
    if (it == args_.end()) return def;
    read_.insert(arg);
    auto v = toFloats(it->second.attribute("val").value(), L_.x.loc(it->second), "argument '" + arg + "'");
    if (v.size() != def.size())
      fail(L_.x.loc(it->second), file_ + ": argument '" + arg + "' must be " + std::to_string(def.size()) +
                                     " number(s), got " + std::to_string(v.size()));
    return v;
  }
  TextureRef getTexture(const std::string& arg) override {
    TextureRef r;
    auto it = args_.find(arg);
    if (it == args_.end()) return r;
    read_.insert(arg);
    const SourceLoc where = L_.x.loc(it->second);
    const int id = int(toInt(it->second.attribute("val").value(), where, "argument '" + arg + "' (a texture id)"));
    if (id < 0) return r;  // none: reads as white
    r.texture = L_.texture(id, r.inputGamma, where);
    return r;
  }
  bool hasElement(const std::string& elem) const override { return bool(ref_.find(elem)); }
  std::string getAttr(const std::string& elem, const std::string& attr, const std::string& def) override {
    ParamNodeView n = ref_.find(elem);
    readElems_.insert(elem.substr(0, elem.find('/')));
    if (!n) return def;
    ParamAttrView a = n.attribute(attr.c_str());
    return a ? std::string(a.value()) : def;
  }
  void unsupported(const std::string& kind, const std::string& what) override { L_.diag.unsupported(loc(), kind, what); }
  uint64_t streamKey() const override { return streamKey_; }
  // Unread arguments: a warning (another version of the exporter's file); unknown elements: errors.
  void finish() {
    for (auto& [nm, a] : args_)
      if (!read_.count(nm))
        L_.diag.unsupported(L_.x.loc(a), "procedural texture " + file_ + " argument",
                            "argument '" + nm + "' of procedural texture '" + file_ +
                                "' is not known to the native implementation; it is ignored");
    for (auto c : ref_.children()) {
      std::string nm = c.name();
      if (nm != "arg" && !readElems_.count(nm))
        fail(L_.x.loc(c), "unknown element <" + nm + "> in a reference to procedural texture '" + file_ + "'");
    }
  }

 private:
  Loader& L_;
  ParamNodeView ref_;
  std::string file_;
  std::map<std::string, ParamNodeView> args_;
  std::set<std::string> read_, readElems_;
  uint64_t streamKey_;
};

// Procedural textures (type="proc"): the exporter writes its C source beside the scene
// (<code file="...falloff.c" loc="data/proctex_N.c">). It is never executed: a native plugin
// registered under the file's base name computes it (procedural_texture.h), or, with none, a
// located warning and the parameter is rendered untextured.
TextureRef Loader::proceduralRef(int id, ParamNodeView texref) {
  TexEntry& e = textures.at(id);
  ParamNodeView code = e.node.child("code");
  // Windows paths as the exporter writes them ("c:/[Hydra]/…/falloff.c" or with backslashes).
  std::string file = code.attribute("file").value();
  std::replace(file.begin(), file.end(), '\\', '/');
  std::string base = fs::path(file).filename().string();
  if (base.empty()) base = e.node.attribute("name").value();
  const std::string stem = fs::path(base).stem().string();
  const auto& reg = ProceduralRegistry::instance();
  if (!reg.has(stem)) {
    diag.unsupported(x.loc(texref), "procedural texture " + base,
                     "procedural texture '" + base + "' (textures_lib id " + std::to_string(id) + ", line " +
                         std::to_string(x.loc(e.node).line) + ") is not implemented (implemented: " +
                         joinNames(reg.names()) + "); the parameter is rendered untextured (its own value)");
    return TextureRef{};
  }
  // The stream key: textures_lib id and the ordinal of this reference (the loader reads the file
  // in one fixed order), never an address (procedural_texture.h).
  ProceduralInputImpl in(*this, texref, base, (uint64_t(uint32_t(id)) << 32) | uint64_t(proceduralRefs++));
  TextureRef r;
  r.procedural = std::shared_ptr<const ProceduralTexture>(reg.create("procedural texture", stem, x.loc(texref), in));
  in.finish();
  return r;
}

// Indexes textures_lib: structural checks only; files are read on first reference.
void Loader::indexTextures() {
  for (auto& [id, n] : textureNodes) {
    TexEntry e;
    e.node = n;
    const std::string type = n.attribute("type").value();
    if (type == "proc") {
      e.procedural = true;
      textures[id] = std::move(e);
      continue;
    }
    std::string loc = n.attribute("loc").value();
    if (isBlank(loc.c_str())) loc = n.attribute("path").value();
    if (type != "spectral_bands") {
      // Other type values (none in HydraAPI's image entries) keep the previous behaviour: an image.
      if (isBlank(loc.c_str())) fail(x.loc(n), "<texture> needs a 'loc' attribute");
      e.path = resolve(loc);
    }
    textures[id] = std::move(e);
  }
}

void Loader::loadMeshes() {
  for (auto& [id, n] : meshNodes) {
    // HydraAPI's own attributes (sizes, offsets, bbox of the chunk) are read and ignored.
    checkAttributes(n, {"id", "name", "type", "loc", "bytesize", "offset", "vertNum", "triNum", "dl", "path", "bbox",
                        "light_id"},
                    {"loc"});
    SourceLoc loc = x.loc(n);
    std::string type = n.attribute("type").as_string("vsgf");
    if (type != "vsgf") fail(loc, "unsupported mesh type '" + type + "' (supported: vsgf)");
    if (mem && id >= 0 && size_t(id) < mem->meshes.size()) {
      // As a .vsgf round trip does: normals repaired, texture coordinates always present.
      Mesh m = std::move(mem->meshes[size_t(id)]);
      repairNormals(m);
      if (m.texcoords.empty()) m.texcoords.assign(m.positions.size(), Vec2{});
      m.name = n.attribute("name").value();
      meshIndex[id] = int(scene->meshes.size());
      scene->meshes.push_back(std::move(m));
      continue;
    }
    std::string l = n.attribute("loc").value();
    if (isBlank(l.c_str())) fail(loc, "<mesh> needs a 'loc' attribute");
    std::string path = resolve(l);
    if (!opt.readFile && !existsOnDisk(path)) fail(loc, "mesh file '" + path + "' not found");
    std::string bytes;
    if (!inVfs(path, &bytes)) {
      if (!existsOnDisk(path)) fail(loc, "mesh file '" + path + "' not found");
      bytes = read(path, loc);
    }
    Mesh m = parseVsgf(bytes, path, loc);
    m.name = n.attribute("name").value();
    meshIndex[id] = int(scene->meshes.size());
    scene->meshes.push_back(std::move(m));
  }
}

// Materials that the instances use (after remaps) are built, in id order; materials they reference
// (blend children) on demand. Unused materials_lib entries are skipped without reading them.
void Loader::loadMaterials() {
  for (int id : usedMaterialIds) materialIndex(id, x.loc(materialNodes.at(id)));
  if (!opt.buildMaterials) return;
  for (int i = 0; i < int(materialByIndex.size()); ++i) buildMaterial(i);  // may append referenced ones
}

// The Scene::materials index of materials_lib id `id`, assigned on first use.
int Loader::materialIndex(int id, const SourceLoc& where) {
  auto it = scene->materialIndexById.find(id);
  if (it != scene->materialIndexById.end()) return it->second;
  auto n = materialNodes.find(id);
  if (n == materialNodes.end()) fail(where, "material id " + std::to_string(id) + " is not in materials_lib");
  const int index = int(materialByIndex.size());
  scene->materialIndexById[id] = index;
  scene->materialNames.push_back(n->second.attribute("name").value());
  materialByIndex.push_back(n->second);
  if (opt.buildMaterials) {
    scene->materials.emplace_back();
    materialState.push_back(0);
  }
  return index;
}

const Material* Loader::material(int id, const SourceLoc& where) {
  const int index = materialIndex(id, where);
  if (materialState[index] == 1) fail(where, "material id " + std::to_string(id) + " references itself (cycle)");
  buildMaterial(index);
  return scene->materials[index].get();
}

void Loader::buildMaterial(int index) {
  if (materialState[index] != 0) return;
  materialState[index] = 1;
  ParamNodeView n = materialByIndex[index];
  SourceLoc loc = x.loc(n);
  std::string type = n.attribute("type").value();
  std::string name = n.attribute("name").value();
  const auto& reg = MaterialRegistry::instance();
  if (type.empty()) fail(loc, "material '" + name + "' has no type attribute; registered material types: " + joinNames(reg.names()));
  if (!reg.has(type))
    fail(loc, "unsupported material type '" + type + "' (material '" + name + "'); registered material types: " +
                  (reg.names().empty() ? std::string("(none)") : joinNames(reg.names())));
  MaterialInputImpl in(*this, n, intAttr(n, "id", ""));
  auto m = reg.create("material", type, loc, in);
  if (opt.materialReads) opt.materialReads(in.id(), type, in.readPaths());
  in.finish("material '" + name + "' (type '" + type + "')", {"id", "name", "type", "light_id", "visible"});
  scene->materials[index] = std::move(m);
  materialState[index] = 2;
}

Mat4 Loader::matrixAttr(ParamNodeView n, const char* attr) {
  Mat4 m;
  ParamAttrView a = n.attribute(attr);
  if (!a || isBlank(a.value())) return m;
  auto v = toFloats(a.value(), x.loc(n), std::string("attribute '") + attr + "'");
  if (v.size() != 16) fail(x.loc(n), std::string("attribute '") + attr + "' must have 16 numbers, got " + std::to_string(v.size()));
  std::copy(v.begin(), v.end(), m.m);
  return m;
}

void Loader::loadScene() {
  ParamNodeView sc;
  for (auto s : x.top.children("scenes"))
    if ((sc = s.child("scene"))) break;
  if (!sc) fail(SourceLoc{x.file, 0}, "no <scenes><scene> element");
  std::map<int, std::map<int, int>> remaps;
  for (auto rl : sc.children("remap_lists"))
    for (auto r : rl.children("remap_list")) {
      checkAttributes(r, {"id", "size", "val"}, {"id", "val"});
      int id = intAttr(r, "id", "");
      auto v = toFloats(r.attribute("val").value(), x.loc(r), "remap_list val");
      if (v.size() % 2) fail(x.loc(r), "remap_list val must be 'from to' pairs, got " + std::to_string(v.size()) + " numbers");
      std::map<int, int> m;
      for (size_t i = 0; i < v.size(); i += 2) {
        int to = int(v[i + 1]);
        if (!materialNodes.count(to))
          fail(x.loc(r), "remap_list " + std::to_string(id) + " maps to material id " + std::to_string(to) + " which is not in materials_lib");
        m[int(v[i])] = to;
      }
      if (!remaps.emplace(id, std::move(m)).second) fail(x.loc(r), "duplicate remap_list id " + std::to_string(id));
    }
  // instance_lights first: mesh instances refer to them.
  std::map<int, int> linstIndex;
  for (auto il : sc.children("instance_light")) {
    checkAttributes(il, {"id", "light_id", "matrix", "lgroup_id"}, {"light_id", "matrix"});
    LightInst li;
    li.node = il;
    li.id = intAttrOr(il, "id", int(lightInsts.size()));
    li.lightId = intAttr(il, "light_id", "");
    if (!lightNodes.count(li.lightId))
      fail(x.loc(il), "instance_light light_id " + std::to_string(li.lightId) + " is not in lights_lib");
    li.matrix = matrixAttr(il, "matrix");
    if (!linstIndex.emplace(li.id, int(lightInsts.size())).second) fail(x.loc(il), "duplicate instance_light id " + std::to_string(li.id));
    lightInsts.push_back(li);
  }
  for (auto in : sc.children("instance")) {
    checkAttributes(in, {"id", "mesh_id", "rmap_id", "scn_id", "scn_sid", "matrix", "light_id", "linst_id"},
                    {"mesh_id", "matrix", "rmap_id"});
    SourceLoc loc = x.loc(in);
    Instance inst;
    int meshId = intAttr(in, "mesh_id", "");
    auto mi = meshIndex.find(meshId);
    if (mi == meshIndex.end()) fail(loc, "instance mesh_id " + std::to_string(meshId) + " is not in geometry_lib");
    inst.mesh = mi->second;
    inst.matrix = matrixAttr(in, "matrix");
    {  // finite numbers can still overflow: every world-space vertex must be finite
      const Mesh& mesh = scene->meshes[inst.mesh];
      for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const Vec3 p = inst.matrix.point(mesh.positions[v]);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          fail(loc, "instance matrix maps vertex " + std::to_string(v) + " of mesh '" + mesh.name +
                        "' to a non-finite position");
      }
    }
    int rmap = intAttrOr(in, "rmap_id", -1);
    if (rmap >= 0) {
      auto r = remaps.find(rmap);
      if (r == remaps.end()) fail(loc, "instance rmap_id " + std::to_string(rmap) + " is not in remap_lists");
      inst.remap = r->second;
    }
    int lightId = intAttrOr(in, "light_id", -1);
    if (lightId >= 0) {
      if (!lightNodes.count(lightId)) fail(loc, "instance light_id " + std::to_string(lightId) + " is not in lights_lib");
      int linst = intAttrOr(in, "linst_id", -1);
      if (linst >= 0) {
        auto li = linstIndex.find(linst);
        if (li == linstIndex.end()) fail(loc, "instance linst_id " + std::to_string(linst) + " is not an instance_light id");
        if (lightInsts[li->second].lightId != lightId)
          fail(loc, "instance light_id " + std::to_string(lightId) + " disagrees with instance_light " + std::to_string(linst) +
                        " (light_id " + std::to_string(lightInsts[li->second].lightId) + ")");
        inst.light = li->second;
      } else {
        for (size_t i = 0; i < lightInsts.size(); ++i)
          if (lightInsts[i].lightId == lightId) { inst.light = int(i); break; }
        if (inst.light < 0) fail(loc, "instance light_id " + std::to_string(lightId) + " has no instance_light");
      }
    }
    // Every material id the instance uses must exist (after the remap).
    std::set<uint32_t> ids(scene->meshes[inst.mesh].materialIds.begin(), scene->meshes[inst.mesh].materialIds.end());
    for (uint32_t id : ids) {
      if (id == 0xFFFFFFFFu) continue;
      auto r = inst.remap.find(int(id));
      int to = r == inst.remap.end() ? int(id) : r->second;
      if (!materialNodes.count(to))
        fail(loc, "mesh '" + scene->meshes[inst.mesh].name + "' (id " + std::to_string(meshId) + ") uses material id " +
                      std::to_string(to) + (r == inst.remap.end() ? "" : " (after remap_list " + std::to_string(rmap) + ")") +
                      " which is not in materials_lib");
      usedMaterialIds.insert(to);
    }
    scene->instances.push_back(std::move(inst));
  }
}

void Loader::buildLights() {
  const auto& reg = LightRegistry::instance();
  for (size_t li = 0; li < lightInsts.size(); ++li) {
    const LightInst& L = lightInsts[li];
    ParamNodeView n = lightNodes[L.lightId];
    SourceLoc loc = x.loc(n);
    std::string type = n.attribute("type").value();
    std::string name = n.attribute("name").value();
    if (!reg.has(type))
      fail(loc, "unsupported light type '" + type + "' (light '" + name + "'); registered light types: " +
                    (reg.names().empty() ? std::string("(none)") : joinNames(reg.names())));
    std::vector<Triangle> tris;
    // The emitting triangles: the visible mesh instances tied to this light; without one, a mesh
    // light's <mesh id/> (geometry_lib) under the instance_light matrix.
    struct Source {
      const Mesh* mesh;
      Mat4 matrix;
      Instance* inst;
    };
    std::vector<Source> sources;
    for (Instance& inst : scene->instances)
      if (inst.light == int(li)) sources.push_back({&scene->meshes[inst.mesh], inst.matrix, &inst});
    if (sources.empty())
      if (ParamNodeView mn = n.child("mesh"); mn && std::string(n.attribute("shape").value()) == "mesh") {
        const int mid = intAttr(mn, "id", " (a geometry_lib mesh id)");
        auto mi = meshIndex.find(mid);
        if (mi == meshIndex.end()) fail(x.loc(mn), "mesh light mesh id " + std::to_string(mid) + " is not in geometry_lib");
        sources.push_back({&scene->meshes[mi->second], L.matrix, nullptr});
      }
    for (const Source& src : sources) {
      if (src.inst) src.inst->lightTriangleOffset = int(tris.size());
      appendWorldTriangles(*src.mesh, src.matrix, tris);
    }
    LightInputImpl in(*this, n, L.lightId, L.matrix, std::move(tris));
    auto light = reg.create("light", type, loc, in);
    in.finish("light '" + name + "' (type '" + type + "')", {"id", "name", "type", "visible", "mat_id", "mesh_id"});
    std::string vis = n.attribute("visible").as_string("1");
    light->setVisible(!(vis == "0" || vis == "false"));
    scene->lights.push_back(std::move(light));
    lightLocs.push_back(loc);
  }
}

// The first camera of cam_lib. type="uvn" (HydraAPI's default) or "two_matrices" (<mWorldView>,
// <mProj>: position and orientation from the rigid world-view matrix, fov = 2 atan(1 / mProj[1][1])
// as HydraCore2 reads it). Elements HydraAPI documents that are not implemented warn; others warn
// as unknown (ignored).
void Loader::loadCamera() {
  ParamNodeView cam;
  for (auto c : x.top.children("cam_lib"))
    if ((cam = c.child("camera"))) break;
  if (!cam) return;  // defaults
  Camera& c = scene->camera;
  std::set<std::string> read;
  auto nums = [&](const char* e, size_t count, float* out) {
    read.insert(e);
    ParamNodeView n = cam.child(e);
    if (!n) return false;
    auto v = toFloats(n.attribute("val") ? n.attribute("val").value() : n.text(), x.loc(n), std::string("<") + e + ">");
    if (v.size() != count)
      fail(x.loc(n), std::string("<") + e + "> must be " +
                         (count == 1 ? std::string("one number") : std::to_string(count) + " numbers") + ", got " +
                         std::to_string(v.size()));
    std::copy(v.begin(), v.end(), out);
    return true;
  };
  auto vec = [&](const char* e, Vec3& out) {
    float f[3];
    if (nums(e, 3, f)) out = {f[0], f[1], f[2]};
  };
  const std::string type = cam.attribute("type").as_string("uvn");
  std::string lower = type;
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  nums("fov", 1, &c.fovY);
  nums("nearClipPlane", 1, &c.nearClip);
  nums("farClipPlane", 1, &c.farClip);
  if (lower == "two_matrices") {
    float wv[16], pr[16];
    if (!nums("mWorldView", 16, wv)) fail(x.loc(cam), "a two_matrices camera needs <mWorldView> (16 numbers, row-major)");
    if (!nums("mProj", 16, pr)) fail(x.loc(cam), "a two_matrices camera needs <mProj> (16 numbers, row-major)");
    const Vec3 r0(wv[0], wv[1], wv[2]), r1(wv[4], wv[5], wv[6]), r2(wv[8], wv[9], wv[10]), t(wv[3], wv[7], wv[11]);
    c.position = -(r0 * t.x + r1 * t.y + r2 * t.z);
    c.lookAt = c.position - normalize(r2);
    c.up = normalize(r1);
    if (!(pr[5] != 0.0f)) fail(x.loc(cam.child("mProj")), "<mProj> element [1][1] must not be 0");
    c.fovY = 2.0f * std::atan(1.0f / std::abs(pr[5])) * 180.0f / kPi;
  } else if (lower == "uvn") {
    vec("position", c.position);
    vec("look_at", c.lookAt);
    vec("up", c.up);
  } else {
    fail(x.loc(cam), "camera type must be uvn or two_matrices, got '" + type + "'");
  }
  nums("exposure_mult", 1, &c.exposure);
  float dof = 0;
  nums("enable_dof", 1, &dof);
  float radius = 0;
  nums("dof_lens_radius", 1, &radius);
  c.lensRadius = dof > 0 ? radius : 0.0f;
  if (!(c.lensRadius >= 0)) fail(x.loc(cam.child("dof_lens_radius")), "dof_lens_radius must not be negative");
  c.focalDistance = length(c.lookAt - c.position);  // Hydra focuses on the look_at point
  nums("tiltRotX", 1, &c.tiltRotX);
  nums("tiltRotY", 1, &c.tiltRotY);
  for (const char* shift : {"tiltShiftX", "tiltShiftY"}) {
    float v = 0;
    if (nums(shift, 1, &v) && v != 0.0f)
      diag.unsupported(x.loc(cam.child(shift)), "camera/tiltShift",
                       std::string("camera <") + shift + "> (sensor shift) is not implemented (HydraCore2 does not read it either); the sensor is not shifted");
  }
  for (auto ch : cam.children()) {
    if (read.count(ch.name())) continue;
    diag.unsupported(x.loc(ch), std::string("camera/") + ch.name(),
                     std::string("camera element <") + ch.name() + "> is not read by hydra-fourier; it is ignored");
  }
  if (!(c.fovY > 0 && c.fovY < 180)) fail(x.loc(cam.child("fov")), "camera fov must be in (0, 180) degrees");
  if (!(c.exposure >= 0)) fail(x.loc(cam.child("exposure_mult")), "camera exposure_mult must be >= 0");
  if (!(radius >= 0)) fail(x.loc(cam.child("dof_lens_radius")), "camera dof_lens_radius must be >= 0");
  if (!(length(c.lookAt - c.position) > 0)) fail(x.loc(cam), "camera position and look_at coincide");
  // A degenerate frame would make every camera ray NaN.
  const Vec3 view = c.lookAt - c.position;
  if (!std::isfinite(length(view))) fail(x.loc(cam), "camera position and look_at are too far apart (the distance overflows)");
  const Vec3 side = cross(view / length(view), c.up);
  if (!(length(side) > 1e-6f * length(c.up)) || !std::isfinite(length(side)))
    fail(x.loc(cam.child("up") ? cam.child("up") : cam), "camera up vector is zero or parallel to the viewing direction");
}

void Loader::loadRender() {
  ParamNodeView rs;
  for (auto r : x.top.children("render_lib"))
    if ((rs = r.child("render_settings"))) break;
  if (!rs) return;
  RenderSettings& s = scene->settings;
  auto integer = [&](const char* e, int& out) {
    ParamNodeView n = rs.child(e);
    if (!n) return;
    out = int(toInt(n.attribute("val") ? n.attribute("val").value() : n.text(), x.loc(n), std::string("<") + e + ">"));
  };
  integer("width", s.width);
  integer("height", s.height);
  integer("trace_depth", s.traceDepth);
  if (s.traceDepth == 0) s.traceDepth = 6;  // HydraCore3: 0 means the default
  integer("diff_trace_depth", s.diffTraceDepth);
  integer("maxRaysPerPixel", s.spp);
  if (s.width <= 0 || s.height <= 0) fail(x.loc(rs), "render_settings width and height must be positive");
  if (s.width > 32768 || s.height > 32768)  // the command line's -width/-height limit
    fail(x.loc(rs), "render_settings width x height " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                        " exceeds the largest image, 32768x32768");
  if (s.traceDepth < 0 || s.diffTraceDepth < 0) fail(x.loc(rs), "trace depths must not be negative");
  if (s.spp <= 0) fail(x.loc(rs.child("maxRaysPerPixel")), "maxRaysPerPixel must be positive");
  // HydraCore2 with caustics off lets shadow rays through its transparent materials (times their
  // transparency colour and fog) and drops the caustic paths instead; here glass blocks shadow rays
  // and light reaches through it by the transmitted paths, caustics included.
  if (ParamNodeView mc = rs.child("method_caustic")) {
    const std::string v = mc.text();
    if (v.find("none") != std::string::npos || v.find("disabled") != std::string::npos)
      for (const auto& m : scene->materials)
        if (m && m->typeName() == "hydra_material" && (m->flags() & kTransmission) && (m->flags() & (kSpecular | kGlossy))) {
          diag.unsupported(x.loc(mc), "render_settings/method_caustic none (transparent shadows)",
                           "HydraCore2's shadows through transparent materials with caustics off are not implemented; "
                           "glass blocks shadow rays and light reaches through it by the refracted paths (caustics kept)");
          break;
        }
  }
  // Every other child: HydraCore2/3's own settings are read and ignored (their effect is the path
  // tracer's); anything else is a located warning naming it and the nearest read name, an error
  // under --strict, so that a typo (<maxRaysPerPixels>) never passes silently.
  {
    static const std::vector<std::string> readNames = {"width", "height", "trace_depth", "diff_trace_depth",
                                                       "maxRaysPerPixel", "method_caustic", "integrator"};
    static const std::set<std::string> hydraIgnored = {
        "method_primary", "method_secondary", "method_tertiary", "shadows",        "pt_error",
        "minRaysPerPixel", "qmc_variant",     "draw_tiles",      "resources_path",  "offline_pt",
        "tmGamma",         "envclamp",        "bsdfclamp",       "clamping",        "separate_swap",
        "forceGPUFrameBuffer", "evalgbuffer", "dont_run",        "scenePrepass",    "outputRedirect",
        "mlt_plarge",      "mlt_iters_mult",  "mlt_burn_iters",  "mlt_med_enable",  "mlt_med_threshold",
        "mmlt_burn_iters", "mmlt_multBrightness", "mmlt_step_power", "mmlt_step_size", "mmlt_threads"};
    for (ParamNodeView ch : rs.children()) {
      const std::string name = ch.name();
      if (std::find(readNames.begin(), readNames.end(), name) != readNames.end() || hydraIgnored.count(name)) continue;
      std::vector<std::string> all = readNames;
      all.insert(all.end(), hydraIgnored.begin(), hydraIgnored.end());
      const std::string near = nearestName(name, all);
      diag.unsupported(x.loc(ch), "render_settings/" + name,
                       "render setting <" + name + "> is not known to hydra-fourier; it is ignored" +
                           (near.empty() ? std::string() : " (did you mean <" + near + ">?)"));
    }
  }
  // Our own element: <integrator type="NAME"> <param val="..."/> ... </integrator>.
  if (ParamNodeView in = rs.child("integrator")) {
    IntegratorSpec& spec = scene->integrator;
    spec.loc = x.loc(in);
    std::string t = in.attribute("type").value();
    if (!isBlank(t.c_str())) spec.type = t;
    for (auto p : in.children()) {
      std::string v = p.attribute("val") ? p.attribute("val").value() : p.text();
      v.erase(0, v.find_first_not_of(" \t\r\n"));
      v.erase(v.find_last_not_of(" \t\r\n") + 1);
      if (spec.params.has(p.name())) fail(x.loc(p), std::string("integrator parameter '") + p.name() + "' given twice");
      spec.params.set(p.name(), v, x.loc(p));
    }
  }
  // Every other Hydra render setting (method_primary, qmc_variant, ...) is ignored, as HydraCore3 does.
}

}  // namespace

namespace {

// Builds the scene from L.x (parsed) in dependency order.
void buildAll(Loader& L, Scene& scene) {
  L.indexLib("spectra_lib", "spectrum", L.spectrumNodes);
  L.indexLib("textures_lib", "texture", L.textureNodes);
  L.indexLib("geometry_lib", "mesh", L.meshNodes);
  L.indexLib("materials_lib", "material", L.materialNodes);
  L.indexLib("lights_lib", "light", L.lightNodes);

  L.loadSpectra();
  L.indexTextures();
  L.loadMeshes();
  L.loadScene();
  L.loadMaterials();
  L.buildLights();
  L.loadCamera();
  L.loadRender();

  // Scene bounds for directional and environment lights.
  preprocessLightsWithBounds(scene, SourceLoc{L.x.file, 0}, L.lightLocs);
  for (const Warning& w : L.diag.warnings()) scene.warnings.push_back(w);
}

}  // namespace

std::unique_ptr<Scene> loadHydraScene(const std::string& path, const LoadOptions& opt) {
  auto scene = std::make_unique<Scene>();
  Loader L;
  L.opt = opt;
  L.diag = Diagnostics(opt.strict);
  L.scene = scene.get();
  L.x.file = path;
  L.x.bytes = readFileBytes(path, opt, SourceLoc{});
  scene->path = path;
  L.dir = !opt.sceneDir.empty() ? opt.sceneDir : fs::path(path).parent_path().string();
  if (L.dir.empty()) L.dir = ".";
  scene->dir = L.dir;
  parseXml(L.x);
  buildAll(L, *scene);
  return scene;
}

std::unique_ptr<Scene> buildHydraDocument(ParamNode doc, SceneDescription& mem, const std::string& dir) {
  auto scene = std::make_unique<Scene>();
  Loader L;
  L.opt.strict = mem.strict;
  L.diag = Diagnostics(mem.strict);
  L.scene = scene.get();
  L.mem = &mem;
  L.x.file = mem.path;
  L.x.root = std::move(doc);
  linkParents(L.x.root);
  L.x.top = &L.x.root;
  scene->path = mem.path;
  L.dir = dir.empty() ? "." : dir;
  scene->dir = L.dir;
  scene->warnings = mem.warnings;
  buildAll(L, *scene);
  return scene;
}

}  // namespace hf
