// textures_lib: entries indexed, image and spectral textures read on first reference, procedural textures.
#include "scene_io/builder/builder.h"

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

#include "hydra_core/base/phase_times.h"
#include "scene_io/image/spectral_texture_files.h"
#include "scene_io/image/texture_files.h"

namespace hf::scene_builder {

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
    scene->spectralTextures.push_back(e.spectral);
    return;
  }
  std::string ext = fs::path(e.path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  const bool onDisk = !inVfs(e.path, nullptr) && existsOnDisk(e.path);
  if (type == "spectral" || (ext == ".exr" && onDisk && hasSpectralChannels(e.path))) {
    if (!onDisk) fail(x.loc(n), "spectral texture file '" + e.path + "' not found (spectral textures are read from disk)");
    e.spectral = loadSpectralEXR(e.path, x.loc(n));
    scene->spectralTextures.push_back(e.spectral);
  }
}

std::shared_ptr<const Texture> Loader::texture(int id, float gamma, const SourceLoc& where) {
  // Reading, decoding and converting texture files: the summary's "textures" phase (nested in the
  // caller's "load"; hydra_core/base/phase_times.h).
  PhaseScope phase("textures");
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
    t = decodeRgba8(reinterpret_cast<const unsigned char*>(bytes.data()) + offset, w, h, gamma,
                    e.node.attribute("name").value());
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

}  // namespace hf::scene_builder
