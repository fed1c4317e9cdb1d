// Texture loaders: .image4ub / .image4f and, through OpenImageIO, PNG/JPEG/EXR, decoded with a
// gamma (hydra_core/shading/texture.h: kGammaSRGB, decodeGamma) into linear RGBA float textures.
#pragma once
#include <memory>
#include <string>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/texture.h"

namespace hf {

// Loaders (fail with "path: what is wrong").
std::shared_ptr<Texture> loadImage4ub(const std::string& path, float gamma, const SourceLoc& loc);
// The .image4ub parser on a file's bytes (`path` names it in messages).
std::shared_ptr<Texture> parseImage4ub(const std::string& bytes, float gamma, const std::string& path, const SourceLoc& loc);
// w x h RGBA8 texels (row 0 first): colour decoded with gamma (one table of the 256 codes), alpha linear.
std::shared_ptr<Texture> decodeRgba8(const unsigned char* rgba, int w, int h, float gamma, const std::string& name);
std::shared_ptr<Texture> loadImageOIIO(const std::string& path, float gamma, const SourceLoc& loc);
// .image4f bytes (8-byte header int32 width, height; then RGBA float32), linear.
std::shared_ptr<Texture> parseImage4f(const std::string& bytes, const std::string& path, const SourceLoc& loc);
// The same decoding from bytes in memory (glTF data: URIs and .glb buffers); `name` gives the
// format by its extension (e.g. "image3.png") and names the image in messages.
std::shared_ptr<Texture> loadImageMemory(const std::string& bytes, const std::string& name, float gamma,
                                         const SourceLoc& loc);

}  // namespace hf
