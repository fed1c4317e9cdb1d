// One entry per fuzzed reader: the bytes of one file in, the reader's verdict out. Shared by the
// libFuzzer targets (fuzz/fuzz_target.cpp, built by scripts/fuzz.sh) and the regression test that
// replays every kept crashing input (tests/core/test_fuzz_regressions.cpp), so both run exactly the
// same code.
//
// The contract every reader must keep, checked here (a violation is a finding, like a crash):
//  * it returns normally (accepted) or throws hf::Error; any other exception (std::bad_alloc,
//    std::out_of_range, ...) escapes to the caller;
//  * a rejection is one non-empty line that names the file (a located message);
//  * what it accepts is sane: finite numbers, indices in range, sizes that match the data.
#pragma once
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "scene_io/gltf/gltf_loader.h"
#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/hydra/ies.h"
#include "hydra_core/film/image.h"
#include "hydra_core/shading/light.h"
#include "hydra_core/shading/spectral_texture.h"
#include "hydra_core/spectra/spectrum.h"
#include "hydra_core/shading/texture.h"
#include "scene_io/hydra/vsgf.h"
#include "integrators/fourier_common.h"
#include "scene_io/hydra/spectrum_files.h"
#include "scene_io/image/spectral_texture_files.h"
#include "scene_io/image/texture_files.h"

namespace hf::fuzz {

struct Outcome {
  bool accepted = false;
  std::string error;      // the hf::Error message when rejected
  std::string violation;  // non-empty: the reader broke its contract (a finding)
};

namespace detail {

inline bool finite3(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// One printable line: printableMessage leaves it as it is. A message hf::Error already cut at 4000
// bytes would be cut again (with another "... (N more bytes)"): its first 3900 bytes are compared,
// ending on a UTF-8 character boundary.
inline bool printableLine(const std::string& m) {
  if (m.size() < 3900) return printableMessage(m) == m;
  size_t k = 3900;
  while (k > 0 && (static_cast<unsigned char>(m[k]) & 0xc0) == 0x80) --k;
  const std::string head = m.substr(0, k);
  return printableMessage(head) == head && printableMessage(m.substr(k)) == m.substr(k);
}

// A message that starts with "<file>:" for one of `files`.
inline bool namesOneOf(const std::string& m, const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    const std::string p = printableMessage(f) + ":";
    if (!f.empty() && m.compare(0, p.size(), p) == 0) return true;
  }
  return false;
}

// A rejection must be one located line of sane length: non-empty, no control characters, starting
// with `where` (the file, or for a scene the folder of the scene) or with "<file>:" for one of the
// files the reader read (`read`: a scene's referenced files, wherever the scene says they are).
inline void checkMessage(Outcome& o, const std::string& where, const std::vector<std::string>& read = {}) {
  if (o.accepted) return;
  const std::string w = printableMessage(where);
  if (o.error.empty()) o.violation = "empty error message";
  else if (!printableLine(o.error)) o.violation = "error message has control characters or bad UTF-8: " + o.error;
  else if (o.error.compare(0, w.size(), w) != 0 && !namesOneOf(o.error, read))
    o.violation = "error message does not start with '" + w + "': " + o.error;
  else if (o.error.size() > 4100) o.violation = "error message of " + std::to_string(o.error.size()) + " bytes: " + o.error.substr(0, 300);
}

template <class F>
Outcome guarded(const std::string& where, F&& f, const std::vector<std::string>* read = nullptr) {
  Outcome o;
  try {
    o.violation = f();
    o.accepted = true;
  } catch (const Error& e) {
    o.error = e.what();
  }
  checkMessage(o, where, read ? *read : std::vector<std::string>{});
  return o;
}

inline std::string checkSpectrum(const TabulatedSpectrum& s) {
  const auto& l = s.lambdas();
  const auto& v = s.values();
  if (l.empty() || l.size() != v.size()) return "accepted spectrum has " + std::to_string(l.size()) + " wavelengths, " +
                                                std::to_string(v.size()) + " values";
  for (size_t i = 0; i < l.size(); ++i) {
    if (!std::isfinite(l[i]) || !std::isfinite(v[i])) return "accepted spectrum has a non-finite sample";
    if (i && !(l[i] > l[i - 1])) return "accepted spectrum wavelengths are not ascending";
  }
  float lam[8] = {0, 359.5f, 360, 500.25f, 829.9f, 830, 1e6f, l[l.size() / 2]};
  float out[8];
  s.evalMany(lam, 8, out);
  for (int k = 0; k < 8; ++k)
    if (!std::isfinite(out[k]) || !std::isfinite(s.eval(lam[k]))) return "accepted spectrum evaluates to a non-finite value";
  return {};
}

inline std::string checkTexture(const Texture& t) {
  if (t.width() <= 0 || t.height() <= 0 || t.texels().size() != size_t(t.width()) * size_t(t.height()))
    return "accepted texture has inconsistent size";
  for (const Vec4& p : t.texels())
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.w))
      return "accepted texture has a non-finite texel";
  Vec4 s = t.sample({0.3f, 0.7f});
  if (!std::isfinite(s.x + s.y + s.z + s.w)) return "texture lookup is not finite";
  return {};
}

inline std::string checkMesh(const Mesh& m) {
  const size_t V = m.positions.size();
  if (m.indices.size() % 3) return "accepted mesh has an index count that is not a multiple of 3";
  for (uint32_t i : m.indices)
    if (i >= V) return "accepted mesh has an index out of range";
  for (const Vec3& p : m.positions)
    if (!finite3(p)) return "accepted mesh has a non-finite position";
  for (const Vec3& n : m.normals)
    if (!finite3(n)) return "accepted mesh has a non-finite normal";
  for (const Vec2& t : m.texcoords)
    if (!std::isfinite(t.x) || !std::isfinite(t.y)) return "accepted mesh has a non-finite texture coordinate";
  if (!m.normals.empty() && m.normals.size() != V) return "accepted mesh has a normal count != vertex count";
  if (m.materialIds.size() != m.indices.size() / 3) return "accepted mesh has a material id count != triangle count";
  return {};
}

// What every loaded scene must satisfy (the Hydra XML and the glTF loader alike).
inline std::string checkScene(const Scene& scene) {
  for (const Mesh& m : scene.meshes)
    if (std::string v = detail::checkMesh(m); !v.empty()) return v;
  for (const Instance& in : scene.instances) {
    if (in.mesh < 0 || size_t(in.mesh) >= scene.meshes.size()) return "instance with a mesh index out of range";
    if (in.light >= 0 && size_t(in.light) >= scene.lights.size()) return "instance with a light index out of range";
    for (const Vec3& p : scene.meshes[size_t(in.mesh)].positions)
      if (!detail::finite3(in.matrix.point(p))) return "accepted instance has a non-finite world-space position";
  }
  for (const auto& s : scene.spectra)
    if (std::string v = detail::checkSpectrum(*s); !v.empty()) return v;
  for (const auto& t : scene.textures)
    if (std::string v = detail::checkTexture(*t); !v.empty()) return v;
  for (const auto& l : scene.lights)
    if (!std::isfinite(l->power()) || l->power() < 0) return "accepted light has a non-finite or negative power";
  const Camera& c = scene.camera;
  if (!detail::finite3(c.position) || !detail::finite3(c.lookAt) || !detail::finite3(c.up) || !std::isfinite(c.exposure))
    return "accepted camera has a non-finite vector";
  if (scene.settings.width <= 0 || scene.settings.height <= 0 || scene.settings.spp <= 0)
    return "accepted render settings are not positive";
  return {};
}

// A private file for the readers that only read from disk (OpenImageIO). Removed by the caller.
inline std::string scratchFile(const char* tag, const char* ext, const std::string& bytes) {
  std::filesystem::path p = std::filesystem::temp_directory_path() /
                            ("hf-fuzz-" + std::to_string(::getpid()) + "-" + tag + ext);
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), std::streamsize(bytes.size()));
  return p.string();
}

struct ScratchGuard {
  std::string path;
  ~ScratchGuard() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

// Every file under <source>/scenes, by its path relative to scenes/, as "<fuzz>/<relative path>".
inline const std::map<std::string, std::string>& sceneFiles() {
  static const std::map<std::string, std::string> files = [] {
    std::map<std::string, std::string> m;
    const std::filesystem::path root = std::filesystem::path(HF_SOURCE_DIR) / "scenes";
    std::error_code ec;
    for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      // Spectral EXR textures are read from disk only (and slowly): not in the virtual file system.
      if (!it->is_regular_file() || it->file_size() > (4u << 20) || it->path().extension() == ".exr") continue;
      std::ifstream f(it->path(), std::ios::binary);
      std::ostringstream ss;
      ss << f.rdbuf();
      m["<fuzz>/" + std::filesystem::relative(it->path(), root).generic_string()] = ss.str();
    }
    return m;
  }();
  return files;
}

}  // namespace detail

// The Hydra XML loader on the bytes of a scene file. Referenced files come from the shipped scenes
// (a virtual file system, so a fuzzed scene reads the real meshes, spectra, textures and IES
// profiles). The scene's folder is <fuzz>/cornell unless the file starts with the comment
// "<!--hf-fuzz-root:FOLDER-->" (FOLDER relative to scenes/; the seed corpus carries it).
// A path outside <fuzz> (an absolute loc="/x.spd") reads as an empty file: the loader's message may
// then name that file (where the damage is: "/x.spd:1: ..."), as it would for a damaged file on disk.
inline Outcome sceneXml(const std::string& bytes) {
  std::string root = "cornell";
  const std::string tag = "<!--hf-fuzz-root:";
  if (bytes.compare(0, tag.size(), tag) == 0) {
    size_t e = bytes.find("-->", tag.size());
    if (e != std::string::npos && e - tag.size() < 200) root = bytes.substr(tag.size(), e - tag.size());
  }
  const std::string file = "<fuzz>/" + root + "/fuzzed_scene.xml";
  std::vector<std::string> read;  // the paths served outside <fuzz>
  return detail::guarded("<fuzz>/", [&]() -> std::string {
    LoadOptions opt;
    opt.sceneDir = "<fuzz>/" + root;
    opt.readFile = [&](const std::string& p) -> std::optional<std::string> {
      if (p == file) return bytes;
      const auto& files = detail::sceneFiles();
      auto it = files.find(p);
      if (it != files.end()) return it->second;
      if (p.rfind("<fuzz>", 0) == 0) return std::nullopt;  // not a shipped file: "not found" from the disk
      read.push_back(p);
      return std::string();  // never read the real disk (a fuzzed path may name anything): an empty file
    };
    return detail::checkScene(*loadHydraScene(file, opt));
  }, &read);
}

inline Outcome vsgf(const std::string& bytes) {
  const std::string file = "fuzzed.vsgf";
  return detail::guarded(file, [&] { return detail::checkMesh(parseVsgf(bytes, file)); });
}

inline Outcome spd(const std::string& bytes) {
  const std::string file = "fuzzed.spd";
  return detail::guarded(file, [&] { return detail::checkSpectrum(parseSpd(bytes, file)); });
}

// The CSV reader; the first column named in the header that is not the wavelength when the file's
// first line is "#column:NAME" (exercises the column choice), else column 1.
inline Outcome csv(const std::string& bytes) {
  const std::string file = "fuzzed.csv";
  std::string column;
  if (bytes.rfind("#column:", 0) == 0) column = bytes.substr(8, bytes.find('\n') == std::string::npos ? std::string::npos : bytes.find('\n') - 8);
  return detail::guarded(file, [&] { return detail::checkSpectrum(parseCsvSpectrum(bytes, file, column)); });
}

inline Outcome image4ub(const std::string& bytes) {
  const std::string file = "fuzzed.image4ub";
  return detail::guarded(file, [&] { return detail::checkTexture(*parseImage4ub(bytes, 2.2f, file, SourceLoc{})); });
}

inline Outcome ies(const std::string& bytes) {
  const std::string file = "fuzzed.ies";
  return detail::guarded(file, [&]() -> std::string {
    IesProfile p = parseIes(bytes, file);
    if (p.values.size() != p.vertical.size() * p.horizontal.size() || p.values.empty())
      return "accepted IES table size != angle counts";
    for (float v : p.values)
      if (!std::isfinite(v) || v < 0 || v > 1) return "accepted IES value outside [0, 1] after normalisation";
    for (float a : p.vertical)
      if (!std::isfinite(a)) return "accepted IES vertical angle is not finite";
    for (float a : p.horizontal)
      if (!std::isfinite(a)) return "accepted IES horizontal angle is not finite";
    for (float th : {0.0f, 33.3f, 90.0f, 179.0f})
      for (float ph : {0.0f, 45.0f, 100.0f, 270.0f, 359.0f})
        if (!std::isfinite(p.eval(th, ph))) return "IES profile evaluates to a non-finite value";
    return {};
  });
}

// The coefficient EXR reader (hydra-fourier convert, merge); OpenImageIO reads files only.
inline Outcome exrCoeffs(const std::string& bytes) {
  detail::ScratchGuard g{detail::scratchFile("coeffs", ".coeffs.exr", bytes)};
  return detail::guarded(g.path, [&]() -> std::string {
    fourier::CoeffFramebuffer fb = readCoefficientImage(g.path);
    if (fb.width() <= 0 || fb.height() <= 0 || fb.size() < 1 || fb.size() > fourier::kMaxCoeffs)
      return "accepted coefficient image has an invalid size";
    for (int y = 0; y < fb.height(); ++y)
      for (int x = 0; x < fb.width(); ++x) {
        fourier::Coeffs c = fb.pixel(x, y);
        for (int k = 0; k < c.n; ++k)
          if (!std::isfinite(c.c[k])) return "accepted coefficient image has a non-finite coefficient";
      }
    return {};
  });
}

// The multispectral (S0.<λ>nm) EXR texture reader.
inline Outcome spectralExr(const std::string& bytes) {
  detail::ScratchGuard g{detail::scratchFile("spectral", ".exr", bytes)};
  return detail::guarded(g.path, [&]() -> std::string {
    auto t = loadSpectralEXR(g.path, SourceLoc{});
    if (t->bands() < 1 || t->width() <= 0 || t->height() <= 0) return "accepted spectral texture has an invalid size";
    float lam[3] = {360, 555, 830}, out[3];
    t->sample({0.5f, 0.5f}, AddressMode::Wrap, AddressMode::Wrap, lam, 3, out);
    for (float v : out)
      if (!std::isfinite(v)) return "spectral texture lookup is not finite";
    return detail::checkTexture(*t->rgbImage());
  });
}

// The glTF 2.0 loader (tinygltf underneath) on the bytes of a .gltf or .glb file. tinygltf reads
// files only: the input goes to a private folder that also holds the external buffer and image of
// tests/data/gltf/textured_box.gltf (so that seed loads whole). A fuzzed external URI is resolved
// against that folder; data: URIs and the GLB binary chunk are read from the input.
inline Outcome gltf(const std::string& bytes) {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("hf-fuzz-" + std::to_string(::getpid()) + "-gltf");
    fs::create_directories(d);
    const fs::path src = fs::path(HF_SOURCE_DIR) / "tests" / "data" / "gltf";
    std::error_code ec;
    for (const char* f : {"textured_box.bin", "textured_box.png"})
      fs::copy_file(src / f, d / f, fs::copy_options::overwrite_existing, ec);
    return d;
  }();
  const std::string path = (dir / "fuzzed.gltf").string();
  detail::ScratchGuard g{path};
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), std::streamsize(bytes.size()));
  }
  return detail::guarded(path, [&]() -> std::string {
    GltfOptions opt;
    opt.width = 16;
    return detail::checkScene(*loadGltfScene(path, opt));
  });
}

struct Target {
  const char* name;
  Outcome (*run)(const std::string& bytes);
};

// The fuzz targets by name (fuzz_<name> executables; tests/data/fuzz_regressions/<name>/).
inline const std::vector<Target>& targets() {
  static const std::vector<Target> t = {{"scene_xml", sceneXml}, {"vsgf", vsgf},           {"spd", spd},
                                        {"csv", csv},             {"image4ub", image4ub},   {"ies", ies},
                                        {"exr_coeffs", exrCoeffs}, {"spectral_exr", spectralExr}, {"gltf", gltf}};
  return t;
}

inline const Target* findTarget(const std::string& name) {
  for (const auto& t : targets())
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace hf::fuzz
