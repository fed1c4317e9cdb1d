// .vsgf binary meshes (HydraAPI "virtual simple geometry format"), little-endian, no padding:
//   header (24 bytes): u64 fileSize (ignored: writers disagree), u32 vertexCount V,
//   u32 indexCount I (3 per triangle), u32 materialsNum (ignored), u32 flags
//   (1 = has tangents, 8 = has no normals);
//   float4 positions[V]; float4 normals[V] (unless flag 8); float4 tangents[V] (if flag 1);
//   float2 texcoords[V]; u32 indices[I]; u32 materialIds[I/3].
// The header is authoritative; the XML's per-array offsets are not used.
#pragma once
#include <string>

#include "hydra_core/base/error.h"
#include "hydra_core/render/scene.h"

namespace hf {

constexpr uint32_t kVsgfHasTangents = 1u;
constexpr uint32_t kVsgfNoNormals = 8u;

// Parses the bytes of a .vsgf file. Fails with "loc: <file>: what is wrong" on truncated data,
// out-of-range indices, non-finite positions or an index count that is not a multiple of 3.
Mesh parseVsgf(const std::string& bytes, const std::string& file, const SourceLoc& loc = {});

// What parseVsgf does to the normals it reads: each is normalised; zero or non-finite ones become
// the area-weighted face normal (or +Y). Other loaders apply it too, so that a mesh written with
// writeVsgf and read back is identical to the mesh they built.
void repairNormals(Mesh& mesh);

// Writes a .vsgf (for tests and tools): flags follow from which arrays are non-empty.
std::string writeVsgf(const Mesh& mesh);
// The size in bytes of writeVsgf(mesh), without writing it.
uint64_t vsgfSize(const Mesh& mesh);

}  // namespace hf
