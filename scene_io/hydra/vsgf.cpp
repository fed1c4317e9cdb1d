#include "vsgf.h"

#include <cmath>
#include <cstring>

namespace hf {

namespace {

struct Reader {
  const std::string& b;
  size_t pos = 0;
  const std::string& file;
  const SourceLoc& loc;
  void need(size_t n, const char* what) const {
    if (pos + n > b.size() || pos + n < pos)
      fail(loc, file + ": truncated .vsgf (" + std::string(what) + " needs " + std::to_string(n) +
                    " bytes at offset " + std::to_string(pos) + ", file has " + std::to_string(b.size()) + ")");
  }
  template <class T>
  T get() {
    T v;
    std::memcpy(&v, b.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
};

}  // namespace

Mesh parseVsgf(const std::string& bytes, const std::string& file, const SourceLoc& loc) {
  Reader r{bytes, 0, file, loc};
  r.need(24, "header");
  (void)r.get<uint64_t>();  // fileSize: ignored (writers disagree whether it includes the header)
  const uint32_t V = r.get<uint32_t>();
  const uint32_t I = r.get<uint32_t>();
  (void)r.get<uint32_t>();  // materialsNum
  const uint32_t flags = r.get<uint32_t>();
  if (I % 3 != 0) fail(loc, file + ": .vsgf index count " + std::to_string(I) + " is not a multiple of 3");
  const bool hasNormals = !(flags & kVsgfNoNormals);
  const bool hasTangents = (flags & kVsgfHasTangents) != 0;
  const uint64_t need = uint64_t(V) * 16 * (1 + hasNormals + hasTangents) + uint64_t(V) * 8 + uint64_t(I) * 4 +
                        uint64_t(I / 3) * 4;
  if (need > bytes.size() - 24)
    fail(loc, file + ": truncated .vsgf: header says " + std::to_string(V) + " vertices, " + std::to_string(I) +
                  " indices (flags " + std::to_string(flags) + ") = " + std::to_string(need + 24) +
                  " bytes, file has " + std::to_string(bytes.size()));
  Mesh m;
  auto readVec4s = [&](std::vector<Vec3>& out, const char* what) {
    r.need(size_t(V) * 16, what);
    out.resize(V);
    for (uint32_t i = 0; i < V; ++i) {
      float f[4];
      std::memcpy(f, bytes.data() + r.pos, 16);
      r.pos += 16;
      out[i] = {f[0], f[1], f[2]};
    }
  };
  readVec4s(m.positions, "positions");
  for (uint32_t i = 0; i < V; ++i) {
    const Vec3& p = m.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      fail(loc, file + ": .vsgf vertex " + std::to_string(i) + " has a non-finite position");
  }
  if (hasNormals) readVec4s(m.normals, "normals");
  if (hasTangents) readVec4s(m.tangents, "tangents");
  r.need(size_t(V) * 8, "texcoords");
  m.texcoords.resize(V);
  for (uint32_t i = 0; i < V; ++i) {
    float f[2];
    std::memcpy(f, bytes.data() + r.pos, 8);
    r.pos += 8;
    m.texcoords[i] = {std::isfinite(f[0]) ? f[0] : 0.0f, std::isfinite(f[1]) ? f[1] : 0.0f};
  }
  r.need(size_t(I) * 4, "indices");
  m.indices.resize(I);
  if (I) std::memcpy(m.indices.data(), bytes.data() + r.pos, size_t(I) * 4);
  r.pos += size_t(I) * 4;
  for (uint32_t i = 0; i < I; ++i)
    if (m.indices[i] >= V)
      fail(loc, file + ": .vsgf index " + std::to_string(i) + " = " + std::to_string(m.indices[i]) +
                    " is out of range (" + std::to_string(V) + " vertices)");
  repairNormals(m);
  r.need(size_t(I / 3) * 4, "material ids");
  m.materialIds.resize(I / 3);
  if (I) std::memcpy(m.materialIds.data(), bytes.data() + r.pos, size_t(I / 3) * 4);
  return m;
}

void repairNormals(Mesh& m) {
  const uint32_t V = uint32_t(m.positions.size()), I = uint32_t(m.indices.size());
  for (auto& n : m.normals) {
    float l = length(n);
    n = (std::isfinite(l) && l > 0) ? n / l : Vec3(0.0f);  // repaired below from the faces
  }
  // Zero or non-finite normals in the file: replace by the area-weighted face normal.
  if (!m.normals.empty()) {
    std::vector<Vec3> acc;
    for (uint32_t i = 0; i < V; ++i)
      if (dot(m.normals[i], m.normals[i]) == 0) {
        if (acc.empty()) {
          acc.assign(V, Vec3(0.0f));
          for (uint32_t t = 0; t + 2 < I; t += 3) {
            const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
            Vec3 fn = cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
            acc[a] += fn, acc[b] += fn, acc[c] += fn;
          }
        }
        Vec3 n = normalize(acc[i]);
        m.normals[i] = dot(n, n) > 0 ? n : Vec3(0, 1, 0);
      }
  }
}

uint64_t vsgfSize(const Mesh& m) {
  const uint64_t V = m.positions.size(), I = m.indices.size();
  return 24 + V * 16 * (1 + !m.normals.empty() + !m.tangents.empty()) + V * 8 + I * 4 + (I / 3) * 4;
}

std::string writeVsgf(const Mesh& m) {
  const uint32_t V = uint32_t(m.positions.size());
  const uint32_t I = uint32_t(m.indices.size());
  uint32_t flags = 0;
  if (m.normals.empty()) flags |= kVsgfNoNormals;
  if (!m.tangents.empty()) flags |= kVsgfHasTangents;
  std::string out;
  auto put = [&](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  uint64_t size = 0;
  put(&size, 8);
  put(&V, 4);
  put(&I, 4);
  uint32_t mats = 1;
  put(&mats, 4);
  put(&flags, 4);
  auto put4 = [&](const std::vector<Vec3>& v, float w) {
    for (const auto& p : v) {
      float f[4] = {p.x, p.y, p.z, w};
      put(f, 16);
    }
  };
  put4(m.positions, 1);
  if (!m.normals.empty()) put4(m.normals, 0);
  if (!m.tangents.empty()) put4(m.tangents, 1);
  for (uint32_t i = 0; i < V; ++i) {
    Vec2 t = i < m.texcoords.size() ? m.texcoords[i] : Vec2{};
    put(&t.x, 4);
    put(&t.y, 4);
  }
  if (I) put(m.indices.data(), size_t(I) * 4);
  for (uint32_t t = 0; t < I / 3; ++t) {
    uint32_t id = t < m.materialIds.size() ? m.materialIds[t] : 0;
    put(&id, 4);
  }
  size = out.size();
  std::memcpy(out.data(), &size, 8);
  return out;
}

}  // namespace hf
