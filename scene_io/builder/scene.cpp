// Instances, lights, camera and render settings of a scene document; the build order.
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

#include "hydra_core/geometry/scene_bounds.h"

namespace hf::scene_builder {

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

void readRenderSettings(const Document& x, ParamNodeView rs, RenderSettings& s, IntegratorSpec& spec, Diagnostics& diag) {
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
  if (s.spp <= 0) fail(x.loc(rs.child("maxRaysPerPixel") ? rs.child("maxRaysPerPixel") : rs), "maxRaysPerPixel must be positive");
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
  // Our own element: <integrator type="NAME"> <param val="..."/> ... </integrator> (replaces the
  // integrator given before, with all its parameters).
  if (ParamNodeView in = rs.child("integrator")) {
    spec = IntegratorSpec{};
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
}

void Loader::loadRender() {
  ParamNodeView rs;
  for (auto r : x.top.children("render_lib"))
    if ((rs = r.child("render_settings"))) break;
  if (!rs) return;
  readRenderSettings(x, rs, scene->settings, scene->integrator, diag);
  // HydraCore2 with caustics off lets shadow rays through its transparent materials (times their
  // transparency colour and fog) and drops the caustic paths instead; here glass blocks shadow rays
  // and light reaches through it by the transmitted paths, caustics included.
  if (ParamNodeView mc = rs.child("method_caustic")) {
    const std::string v = mc.text();
    if (v.find("none") != std::string::npos || v.find("disabled") != std::string::npos)
      for (const auto& m : scene->materials)
        if (m && m->shadowsPassLightWithoutCaustics()) {
          diag.unsupported(x.loc(mc), "render_settings/method_caustic none (transparent shadows)",
                           "HydraCore2's shadows through transparent materials with caustics off are not implemented; "
                           "glass blocks shadow rays and light reaches through it by the refracted paths (caustics kept)");
          break;
        }
  }
}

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

}  // namespace hf::scene_builder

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

std::unique_ptr<Scene> buildSceneFromDocument(ParamNode doc, SceneDescription& mem, const std::string& dir) {
  auto scene = std::make_unique<Scene>();
  scene_builder::Loader L;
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
  scene_builder::buildAll(L, *scene);
  return scene;
}

std::vector<Warning> applyRenderSettings(const ParamNode& settings, const std::string& file, RenderSettings& s,
                                         IntegratorSpec& integrator, bool strict) {
  scene_builder::Document x;
  x.file = file;
  Diagnostics diag(strict);
  scene_builder::readRenderSettings(x, &settings, s, integrator, diag);
  return diag.warnings();
}

}  // namespace hf
