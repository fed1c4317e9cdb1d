// SceneDescription -> its Hydra document (hydraDocument), -> Scene (buildScene: the document built
// by the one scene builder that reads Hydra XML, with the meshes and textures taken from memory)
// and -> Hydra XML files (writeHydraScene: the same document written out).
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

#include "scene_io/scene_builder.h"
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
void linkParents(ParamNode& root) {
  for (ParamNode& c : root.children) {
    c.parent = &root;
    linkParents(c);
  }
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


// ---------------------------------------------------------------------------------------------
// Writer

namespace {

// A material's or light's parameters (the children and attributes of its node) into the document.
void appendParams(ParamNode& x, const ParamNode& n) {
  for (const auto& [k, v] : n.attrs) x.set(k, v);
  for (const auto& c : n.children) x.children.push_back(c);
}

void writeNode(pugi::xml_node x, const ParamNode& n) {
  for (const auto& [k, v] : n.attrs) x.append_attribute(k.c_str()) = v.c_str();
  if (!n.text.empty()) x.text() = n.text.c_str();
  for (const auto& c : n.children) writeNode(x.append_child(c.name.c_str()), c);
}

std::string matrixText(const Mat4& m) { return formatFloats(m.m, 16); }

std::string safeName(const std::string& s) {
  std::string r;
  for (char c : s) r += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  return r.empty() ? std::string("x") : r;
}

}  // namespace

ParamNode hydraDocument(const SceneDescription& d) {
  ParamNode doc;
  ParamNode& tl = doc.add("textures_lib");
  for (size_t i = 0; i < d.textures.size(); ++i) {
    const TextureSource& t = d.textures[i];
    tl.add("texture")
        .set("id", std::to_string(i))
        .set("name", t.name)
        .set("loc", "textures/" + std::to_string(i) + "_" + safeName(t.name));
  }
  ParamNode& ml = doc.add("materials_lib");
  for (const MaterialDef& m : d.materials) {
    ParamNode& x = ml.add("material");
    x.set("id", std::to_string(m.id)).set("name", m.name).set("type", m.type);
    appendParams(x, m.node);
  }
  ParamNode& gl = doc.add("geometry_lib");
  for (size_t i = 0; i < d.meshes.size(); ++i) {
    const Mesh& m = d.meshes[i];
    gl.add("mesh")
        .set("id", std::to_string(i))
        .set("name", m.name)
        .set("type", "vsgf")
        .set("bytesize", std::to_string(vsgfSize(m)))
        .set("loc", "meshes/" + std::to_string(i) + ".vsgf")
        .set("vertNum", std::to_string(m.positions.size()))
        .set("triNum", std::to_string(m.triangleCount()));
  }
  ParamNode& ll = doc.add("lights_lib");
  for (size_t i = 0; i < d.lights.size(); ++i) {
    const LightDef& L = d.lights[i];
    ParamNode& x = ll.add("light");
    x.set("id", std::to_string(i)).set("name", L.name).set("type", L.type);
    if (!L.visible) x.set("visible", "0");
    appendParams(x, L.node);
  }
  {
    const Camera& c = d.camera;
    ParamNode& x = doc.add("cam_lib").add("camera");
    x.set("id", "0").set("name", "camera").set("type", "uvn");
    auto put = [&](const char* n, const std::string& v) { x.add(n).text = v; };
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
  {
    const RenderSettings& s = d.settings;
    ParamNode& x = doc.add("render_lib").add("render_settings");
    x.set("type", "HydraModern").set("id", "0");
    auto put = [&](const char* n, int v) { x.add(n).text = std::to_string(v); };
    put("width", s.width);
    put("height", s.height);
    put("trace_depth", s.traceDepth);
    put("diff_trace_depth", s.diffTraceDepth);
    put("maxRaysPerPixel", s.spp);
    ParamNode& in = x.add("integrator");
    in.set("type", d.integrator.type);
    for (const auto& n : d.integrator.params.names()) in.add(n).set("val", d.integrator.params.getString(n, ""));
  }
  ParamNode& sc = doc.add("scenes").add("scene");
  sc.set("id", "0").set("name", "scene");
  for (size_t i = 0; i < d.lights.size(); ++i)
    sc.add("instance_light")
        .set("id", std::to_string(i))
        .set("light_id", std::to_string(i))
        .set("matrix", matrixText(d.lights[i].matrix));
  for (size_t i = 0; i < d.instances.size(); ++i) {
    const Instance& inst = d.instances[i];
    ParamNode& x = sc.add("instance");
    x.set("id", std::to_string(i)).set("mesh_id", std::to_string(inst.mesh)).set("matrix", matrixText(inst.matrix));
    if (inst.light >= 0) x.set("light_id", std::to_string(inst.light)).set("linst_id", std::to_string(inst.light));
  }
  return doc;
}

std::unique_ptr<Scene> buildScene(SceneDescription desc, const std::string& dir) {
  ParamNode doc = hydraDocument(desc);
  return buildSceneFromDocument(std::move(doc), desc, dir);
}

std::string writeHydraScene(const SceneDescription& d, const std::string& outDir) {
  std::error_code ec;
  fs::create_directories(fs::path(outDir) / "meshes", ec);
  if (ec) fail("cannot create folder '" + (fs::path(outDir) / "meshes").string() + "': " + ec.message());
  if (!d.textures.empty()) fs::create_directories(fs::path(outDir) / "textures", ec);
  if (ec) fail("cannot create folder '" + (fs::path(outDir) / "textures").string() + "': " + ec.message());

  // Every file of the scene is written to a temporary next to its target and all are committed
  // together at the end, or none (output_files.h).
  OutputFiles files;
  const ParamNode doc = hydraDocument(d);
  const ParamNode& tl = *doc.child("textures_lib");
  for (size_t i = 0; i < d.textures.size(); ++i) {
    const TextureSource& t = d.textures[i];
    const std::string rel = *tl.children[i].attr("loc");
    if (t.file.empty()) {
      files.addBytes((fs::path(outDir) / rel).string(), t.bytes);
    } else {
      files.addWith((fs::path(outDir) / rel).string(), [&](const std::string& tmp) {
        std::error_code cec;
        fs::copy_file(t.file, tmp, fs::copy_options::overwrite_existing, cec);
        if (cec) fail("cannot copy texture '" + t.file + "' to '" + (fs::path(outDir) / rel).string() + "': " + cec.message());
      });
    }
  }
  const ParamNode& gl = *doc.child("geometry_lib");
  for (size_t i = 0; i < d.meshes.size(); ++i)
    files.addBytes((fs::path(outDir) / *gl.children[i].attr("loc")).string(), writeVsgf(d.meshes[i]));
  pugi::xml_document x;
  x.append_child(pugi::node_comment)
      .set_value((" Hydra XML written by hydra-fourier convert from " + fs::path(d.path).filename().string() + " ").c_str());
  for (const ParamNode& c : doc.children) writeNode(x.append_child(c.name.c_str()), c);
  const std::string xmlPath = (fs::path(outDir) / "scene.xml").string();
  std::ostringstream xml;
  x.save(xml, "  ");
  files.addBytes(xmlPath, xml.str());
  files.commit();
  return xmlPath;
}

}  // namespace hf
