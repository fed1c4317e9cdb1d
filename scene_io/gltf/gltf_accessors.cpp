// Accessors, bufferViews and indices of a glTF model, validated before a byte is read. See gltf_translator.h.
#include "scene_io/gltf/gltf_translator.h"

namespace hf::gltf_detail {

std::string Gltf::accName(int a, const std::string& what) const {
  return "accessor " + std::to_string(a) + quote(a >= 0 && size_t(a) < model.accessors.size() ? model.accessors[a].name : "") +
         " (" + what + ")";
}

const unsigned char* Gltf::viewData(int bv, size_t offset, size_t count, size_t elemSize, size_t stride,
                              const std::string& who) const {
  if (bv < 0 || size_t(bv) >= model.bufferViews.size())
    error(who + ": bufferView " + std::to_string(bv) + " does not exist (the file has " +
          std::to_string(model.bufferViews.size()) + ")");
  const tinygltf::BufferView& v = model.bufferViews[bv];
  if (v.buffer < 0 || size_t(v.buffer) >= model.buffers.size())
    error(who + ": bufferView " + std::to_string(bv) + " refers to buffer " + std::to_string(v.buffer) +
          ", which does not exist (the file has " + std::to_string(model.buffers.size()) + ")");
  const tinygltf::Buffer& b = model.buffers[v.buffer];
  if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset)
    error(who + ": bufferView " + std::to_string(bv) + " (byteOffset " + std::to_string(v.byteOffset) +
          ", byteLength " + std::to_string(v.byteLength) + ") exceeds buffer " + std::to_string(v.buffer) + quote(b.uri.rfind("data:", 0) == 0 ? "" : b.uri) +
          " of " + std::to_string(b.data.size()) + " bytes" + (b.data.empty() ? " (missing or empty)" : ""));
  if (count == 0) return b.data.data() + v.byteOffset;
  const size_t need = offset + stride * (count - 1) + elemSize;
  if (offset > v.byteLength || need > v.byteLength || need < offset)
    error(who + ": " + std::to_string(count) + " elements of " + std::to_string(elemSize) + " bytes (stride " +
          std::to_string(stride) + ") from byte offset " + std::to_string(offset) + " need " + std::to_string(need) +
          " bytes, bufferView " + std::to_string(bv) + " has " + std::to_string(v.byteLength));
  return b.data.data() + v.byteOffset + offset;
}

double Gltf::decode(const unsigned char* p, int ct, bool normalized) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
    case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return normalized ? v / 4294967295.0 : v; }
    case TINYGLTF_COMPONENT_TYPE_INT: { int32_t v; std::memcpy(&v, p, 4); return v; }
  }
  return 0;
}

std::vector<double> Gltf::readAccessor(int a, int ncomp, const std::string& what, size_t* countOut) const {
  const std::string who = accName(a, what);
  if (a < 0 || size_t(a) >= model.accessors.size())
    error(who + ": accessor " + std::to_string(a) + " does not exist (the file has " + std::to_string(model.accessors.size()) + ")");
  const tinygltf::Accessor& acc = model.accessors[a];
  const int n = componentCount(acc.type), cs = componentSize(acc.componentType);
  if (n != ncomp) error(who + ": type must be " + typeName(ncomp) + ", got " + (n ? typeName(n) : "an unknown type"));
  if (cs == 0) error(who + ": unknown componentType " + std::to_string(acc.componentType));
  const size_t elem = size_t(n) * cs;
  // Extents are checked before anything is allocated: the data must lie in the file. An accessor
  // without a bufferView (zeros, optionally sparse) is limited to 2^26 elements.
  const unsigned char* p = nullptr;
  size_t stride = elem;
  if (acc.bufferView >= 0) {
    if (size_t(acc.bufferView) < model.bufferViews.size() && model.bufferViews[acc.bufferView].byteStride) {
      stride = model.bufferViews[acc.bufferView].byteStride;
      if (stride < elem)
        error(who + ": bufferView " + std::to_string(acc.bufferView) + " byteStride " + std::to_string(stride) +
              " is smaller than the element size " + std::to_string(elem));
    }
    if (acc.count > (size_t(1) << 40)) error(who + ": count " + std::to_string(acc.count) + " is too large");
    p = viewData(acc.bufferView, acc.byteOffset, acc.count, elem, stride, who);
  } else if (acc.count > (size_t(1) << 26)) {
    error(who + ": count " + std::to_string(acc.count) + " without a bufferView is too large (at most 2^26)");
  }
  std::vector<double> out(acc.count * size_t(n), 0.0);
  if (p) {
    for (size_t i = 0; i < acc.count; ++i)
      for (int k = 0; k < n; ++k) out[i * n + k] = decode(p + i * stride + size_t(k) * cs, acc.componentType, acc.normalized);
  }
  if (acc.sparse.isSparse) {
    const size_t sc = size_t(std::max(0, acc.sparse.count));
    const int ict = acc.sparse.indices.componentType, ics = componentSize(ict);
    if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      error(who + ": sparse indices must be unsigned byte, short or int");
    const unsigned char* ip = viewData(acc.sparse.indices.bufferView, size_t(std::max(0, acc.sparse.indices.byteOffset)), sc,
                                       size_t(ics), size_t(ics), who + " sparse indices");
    const unsigned char* vp = viewData(acc.sparse.values.bufferView, size_t(std::max(0, acc.sparse.values.byteOffset)), sc,
                                       elem, elem, who + " sparse values");
    for (size_t i = 0; i < sc; ++i) {
      const size_t idx = size_t(decode(ip + i * ics, ict, false));
      if (idx >= acc.count)
        error(who + ": sparse index " + std::to_string(idx) + " (element " + std::to_string(i) + ") is out of range (count " +
              std::to_string(acc.count) + ")");
      for (int k = 0; k < n; ++k) out[idx * n + k] = decode(vp + i * elem + size_t(k) * cs, acc.componentType, acc.normalized);
    }
  }
  if (countOut) *countOut = acc.count;
  return out;
}

std::string Gltf::byteOffsetOf(int a, size_t i) const {
  const tinygltf::Accessor& acc = model.accessors[a];
  if (acc.bufferView < 0 || size_t(acc.bufferView) >= model.bufferViews.size()) return "";
  const tinygltf::BufferView& v = model.bufferViews[acc.bufferView];
  size_t elem = size_t(componentCount(acc.type)) * componentSize(acc.componentType);
  size_t stride = v.byteStride ? v.byteStride : elem;
  return ", byte offset " + std::to_string(v.byteOffset + acc.byteOffset + i * stride) + " in buffer " + std::to_string(v.buffer);
}

std::vector<uint32_t> Gltf::readIndices(int a, size_t vertexCount, const std::string& what) const {
  const std::string who = accName(a, what);
  if (a < 0 || size_t(a) >= model.accessors.size())
    error(who + ": accessor " + std::to_string(a) + " does not exist (the file has " + std::to_string(model.accessors.size()) + ")");
  const int ct = model.accessors[a].componentType;
  if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    error(who + ": indices must be unsigned byte, short or int (componentType " + std::to_string(ct) + ")");
  if (model.accessors[a].normalized) error(who + ": indices must not be normalized");
  std::vector<double> v = readAccessor(a, 1, what);
  std::vector<uint32_t> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] < double(vertexCount)))
      error(who + ": index " + std::to_string(uint64_t(v[i])) + " at element " + std::to_string(i) + byteOffsetOf(a, i) +
            " is out of range (the primitive has " + std::to_string(vertexCount) + " vertices)");
    out[i] = uint32_t(v[i]);
  }
  return out;
}

}  // namespace hf::gltf_detail
