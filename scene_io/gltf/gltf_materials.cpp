// glTF textures and materials -> texture sources and `gltf` material elements. See gltf_translator.h.
#include "scene_io/gltf/gltf_translator.h"

namespace hf::gltf_detail {

int Gltf::textureSource(int tex, const std::string& who) {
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

bool Gltf::addTexture(ParamNode& node, int texIndex, const tinygltf::ExtensionMap& ext, const std::string& gamma,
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

double Gltf::extNumber(const tinygltf::ExtensionMap& ext, const char* e, const char* k, double def) {
  auto it = ext.find(e);
  if (it == ext.end() || !it->second.IsObject() || !it->second.Has(k)) return def;
  const tinygltf::Value& v = it->second.Get(k);
  return v.IsNumber() ? v.GetNumberAsDouble() : def;
}

int Gltf::material(int gi) {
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

}  // namespace hf::gltf_detail
