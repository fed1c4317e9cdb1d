// The glTF node tree: instances, cameras, punctual and emissive lights; the whole translation. See gltf_translator.h.
#include "scene_io/gltf/gltf_translator.h"

namespace hf::gltf_detail {

Mat4d Gltf::localMatrix(const tinygltf::Node& n, int ni) const {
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

void Gltf::visit(int ni, const Mat4d& parent, std::vector<int>& stack) {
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

std::string Gltf::gnum(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void Gltf::punctualLight(const LightPlacement& p) {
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

void Gltf::chooseCamera() {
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

void Gltf::frameBounds() {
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

std::string Gltf::jsonText() const {
  // A .glb's binary chunk (often most of the file) is not read: only its header and JSON chunk.
  std::ifstream f(path, std::ios::binary);
  char header[20] = {};
  f.read(header, 20);
  const std::streamsize got = f.gcount();
  if (got == 20 && std::memcmp(header, "glTF", 4) == 0) {
    uint32_t len = 0;
    std::memcpy(&len, header + 12, 4);
    std::error_code ec;
    const uintmax_t size = std::filesystem::file_size(path, ec);
    if (std::memcmp(header + 16, "JSON", 4) != 0 || ec || len > size - 20) return {};
    std::string json(len, '\0');
    f.read(json.data(), std::streamsize(len));
    if (f.gcount() != std::streamsize(len)) return {};
    return json;
  }
  std::string text(header, size_t(std::max<std::streamsize>(got, 0)));
  text.append(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return text;
}

std::vector<std::string> Gltf::requiredExtensions() const {
  std::vector<std::string> out;
  const nlohmann::json j = nlohmann::json::parse(jsonText(), nullptr, /*allow_exceptions=*/false);
  if (j.is_object() && j.contains("extensionsRequired") && j["extensionsRequired"].is_array())
    for (const auto& e : j["extensionsRequired"])
      if (e.is_string()) out.push_back(e.get<std::string>());
  return out;
}

void Gltf::unsupportedRequired(const std::vector<std::string>& names) const {
  error("required extension(s) not supported: " + joinNames(names) + " (supported: " + joinNames(kSupportedExtensions) +
        ")");
}

void Gltf::run() {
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
  // Properties the glTF 2.0 specification does not have (typos): warnings (gltf_properties.cpp).
  for (const auto& [kind, msg] : unknownGltfProperties(jsonText())) warn(kind, msg);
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

}  // namespace hf::gltf_detail
