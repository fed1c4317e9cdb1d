// glTF primitives -> meshes (positions, normals, tangents, texture coordinates, material ids). See gltf_translator.h.
#include "scene_io/gltf/gltf_translator.h"

namespace hf::gltf_detail {

int Gltf::primitiveMesh(int mi, int pi) {
  auto key = std::make_pair(mi, pi);
  auto it = primMesh.find(key);
  if (it != primMesh.end()) return it->second;
  const tinygltf::Mesh& gm = model.meshes[mi];
  const tinygltf::Primitive& p = gm.primitives[pi];
  const std::string who = "mesh " + std::to_string(mi) + quote(gm.name) + " primitive " + std::to_string(pi);
  const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
  if (mode == TINYGLTF_MODE_POINTS || mode == TINYGLTF_MODE_LINE || mode == TINYGLTF_MODE_LINE_LOOP ||
      mode == TINYGLTF_MODE_LINE_STRIP) {
    warn(who + ": points and lines are not rendered (only triangles)");
    return primMesh[key] = -1;
  }
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
    error(who + ": unknown primitive mode " + std::to_string(mode));
  if (!p.targets.empty()) warn(who + ": morph targets are not supported; the base shape is rendered");
  if (p.attributes.count("COLOR_0"))
    warn(who + ": vertex colours (COLOR_0) are not supported; the material's base colour is used alone");
  if (p.extensions.count("KHR_draco_mesh_compression"))
    error(who + ": KHR_draco_mesh_compression is not supported");
  auto attr = [&](const char* name) {
    auto a = p.attributes.find(name);
    return a == p.attributes.end() ? -1 : a->second;
  };
  const int posA = attr("POSITION");
  if (posA < 0) error(who + ": has no POSITION attribute");
  const int matId = material(p.material);
  const MatInfo info = matInfo[matId];

  Mesh m;
  m.name = (gm.name.empty() ? "mesh" + std::to_string(mi) : gm.name) + (gm.primitives.size() > 1 ? "_" + std::to_string(pi) : "");
  size_t V = 0;
  std::vector<double> P = readAccessor(posA, 3, "POSITION of " + who, &V);
  m.positions.resize(V);
  for (size_t i = 0; i < V; ++i) {
    const Vec3 v(static_cast<float>(P[3 * i]), static_cast<float>(P[3 * i + 1]), static_cast<float>(P[3 * i + 2]));
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      error(accName(posA, "POSITION of " + who) + ": element " + std::to_string(i) + byteOffsetOf(posA, i) +
            " is not a finite position");
    m.positions[i] = v;
  }
  // Indices and triangulation.
  std::vector<uint32_t> idx;
  if (p.indices >= 0) {
    idx = readIndices(p.indices, V, "indices of " + who);
  } else {
    idx.resize(V);
    for (size_t i = 0; i < V; ++i) idx[i] = uint32_t(i);
  }
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (idx.size() % 3)
      error((p.indices >= 0 ? accName(p.indices, "indices of " + who) : who) + ": " + std::to_string(idx.size()) +
            " vertices do not form whole triangles");
    m.indices = std::move(idx);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 2; i < idx.size(); ++i) {
      uint32_t a = idx[i - 2], b = idx[i - 1], c = idx[i];
      if (i % 2) std::swap(a, b);
      m.indices.insert(m.indices.end(), {a, b, c});
    }
  } else {
    for (size_t i = 2; i < idx.size(); ++i) m.indices.insert(m.indices.end(), {idx[0], idx[i - 1], idx[i]});
  }
  if (m.indices.empty()) {
    warn(who + ": has no triangles");
    return primMesh[key] = -1;
  }
  // Normals: given (normalised; broken ones repaired from the faces) or generated.
  const int nA = attr("NORMAL");
  std::vector<Vec3> faceAcc;
  auto faceNormals = [&]() -> const std::vector<Vec3>& {
    if (faceAcc.empty()) {
      faceAcc.assign(V, Vec3(0.0f));
      for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
        Vec3 fn = cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);  // area-weighted
        faceAcc[a] += fn, faceAcc[b] += fn, faceAcc[c] += fn;
      }
    }
    return faceAcc;
  };
  m.normals.resize(V);
  std::vector<double> N;
  if (nA >= 0) {
    size_t cnt = 0;
    N = readAccessor(nA, 3, "NORMAL of " + who, &cnt);
    if (cnt != V) error(accName(nA, "NORMAL of " + who) + ": count " + std::to_string(cnt) + " differs from POSITION's " + std::to_string(V));
  }
  for (size_t i = 0; i < V; ++i) {
    Vec3 n = nA >= 0 ? Vec3(float(N[3 * i]), float(N[3 * i + 1]), float(N[3 * i + 2])) : Vec3(0.0f);
    float l = length(n);
    if (!(l > 0) || !std::isfinite(l)) {
      n = normalize(faceNormals()[i]);
      if (!(dot(n, n) > 0)) n = Vec3(0, 1, 0);
    } else {
      n = n / l;
    }
    m.normals[i] = n;
  }
  // Texture coordinates: the set the material's textures use.
  const std::string uvName = "TEXCOORD_" + std::to_string(info.uvSet);
  const int uvA = attr(uvName.c_str());
  if (uvA >= 0) {
    size_t cnt = 0;
    std::vector<double> T = readAccessor(uvA, 2, uvName + " of " + who, &cnt);
    if (cnt != V) error(accName(uvA, uvName + " of " + who) + ": count " + std::to_string(cnt) + " differs from POSITION's " + std::to_string(V));
    m.texcoords.resize(V);
    for (size_t i = 0; i < V; ++i) {
      float u = float(T[2 * i]), v = float(T[2 * i + 1]);
      m.texcoords[i] = {std::isfinite(u) ? u : 0.0f, std::isfinite(v) ? v : 0.0f};
    }
  } else if (info.uvSet != 0) {
    warn(who + ": its material uses " + uvName + ", which the primitive does not have");
  }
  // Tangents: as given (normal maps use the uv frame of the triangle, shading_normal.h).
  const int tA = attr("TANGENT");
  if (tA >= 0) {
    size_t cnt = 0;
    std::vector<double> T = readAccessor(tA, 4, "TANGENT of " + who, &cnt);
    if (cnt != V) error(accName(tA, "TANGENT of " + who) + ": count " + std::to_string(cnt) + " differs from POSITION's " + std::to_string(V));
    m.tangents.resize(V);
    for (size_t i = 0; i < V; ++i) {
      const Vec3 t(static_cast<float>(T[4 * i]), static_cast<float>(T[4 * i + 1]), static_cast<float>(T[4 * i + 2]));
      m.tangents[i] = std::isfinite(length(t)) ? t : Vec3(0.0f);
    }
  } else if (info.normalMap && m.texcoords.empty()) {
    warn(who + ": a normal map without texture coordinates cannot be applied");
  }
  m.materialIds.assign(m.triangleCount(), uint32_t(matId));
  const int index = int(d.meshes.size());
  d.meshes.push_back(std::move(m));
  return primMesh[key] = index;
}

}  // namespace hf::gltf_detail
