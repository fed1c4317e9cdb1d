// Hydra XML scene loader: the XML is parsed once (as a fragment: top-level siblings with no root
// element, or inside a <root> wrapper) into a located scene document (scene_io/param_node.h), which
// the scene builder (scene_io/builder/) turns into a Scene.
#include "scene_io/hydra/hydra_loader.h"

#include <pugixml.hpp>

#include <algorithm>
#include <filesystem>
#include <set>

#include "scene_io/builder/builder.h"

namespace hf {

namespace fs = std::filesystem;

namespace {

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

void parseXml(const std::string& bytes, scene_builder::Document& x) {
  x.root = parseHydraXml(bytes, x.file);
  linkParents(x.root);
  x.top = &x.root;
  bool anyLib = false;
  for (const ParamNode& n : x.root.children)
    if (kLibs.count(n.name)) anyLib = true;
  if (!anyLib && x.root.children.size() == 1) x.top = &x.root.children[0];  // <root> (or any single wrapper element)
}

}  // namespace

ParamNode parseHydraXml(const std::string& bytes, const std::string& file) {
  std::vector<size_t> lineStarts{0};
  for (size_t i = 0; i < bytes.size(); ++i)
    if (bytes[i] == '\n') lineStarts.push_back(i + 1);
  pugi::xml_document doc;
  pugi::xml_parse_result r =
      doc.load_buffer(bytes.data(), bytes.size(), pugi::parse_default | pugi::parse_fragment);
  if (!r) {
    const int line = int(std::upper_bound(lineStarts.begin(), lineStarts.end(), size_t(std::max<ptrdiff_t>(r.offset, 0))) -
                         lineStarts.begin());
    fail(SourceLoc{file, r.offset < 0 ? 0 : line}, std::string("malformed XML: ") + r.description());
  }
  ParamNode root;
  for (pugi::xml_node c : doc.children())
    if (c.type() == pugi::node_element) toParamNode(c, root.children.emplace_back(), lineStarts);
  return root;
}

std::unique_ptr<Scene> loadHydraScene(const std::string& path, const LoadOptions& opt) {
  auto scene = std::make_unique<Scene>();
  scene_builder::Loader L;
  L.opt = opt;
  L.diag = Diagnostics(opt.strict);
  L.scene = scene.get();
  L.x.file = path;
  scene->path = path;
  L.dir = !opt.sceneDir.empty() ? opt.sceneDir : fs::path(path).parent_path().string();
  if (L.dir.empty()) L.dir = ".";
  scene->dir = L.dir;
  parseXml(readFileBytes(path, opt, SourceLoc{}), L.x);
  scene_builder::buildAll(L, *scene);
  return scene;
}

}  // namespace hf
