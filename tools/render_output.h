// What a render writes besides pixels, shared by the render driver (render_driver.cpp) and the
// `merge` command: the EXR header attributes that describe a render (docs/cli.md, "Split renders
// and merging"), the -channels shaping of the RGB image, and small value codecs.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hydra_core/film/image.h"

namespace hf::cli {

using Attributes = std::vector<std::pair<std::string, std::string>>;

// Header attributes of every EXR a render writes (image, coefficient and spectral EXRs).
constexpr const char* kAttrIntegrator = "hydra_fourier:integrator";  // Integrator::describe()
constexpr const char* kAttrFilm = "hydra_fourier:film";              // Film::description()
constexpr const char* kAttrScene = "hydra_fourier:scene";            // the scene path as given
constexpr const char* kAttrSceneHash = "hydra_fourier:sceneHash";    // FNV-1a 64 of the scene file
constexpr const char* kAttrSpp = "hydra_fourier:spp";                // samples per pixel in the file
constexpr const char* kAttrSppRange = "hydra_fourier:sppRange";      // "A:B": samples A..B-1 (or a list)
constexpr const char* kAttrSppRequested = "hydra_fourier:sppRequested";  // "A:B" asked for
constexpr const char* kAttrSeed = "hydra_fourier:seed";
constexpr const char* kAttrExposure = "hydra_fourier:exposure";  // scale of the film mean (hex float)
constexpr const char* kAttrPartial = "hydra_fourier:partial";    // "no" or why and where it stopped

const std::string* findAttribute(const Attributes& a, const std::string& name);
void setAttribute(Attributes& a, const std::string& name, const std::string& value);

// -channels: 1 = luminance (Y of linear sRGB; 8-bit outputs: grey RGB), 3 = RGB, 4 = RGB + alpha 1.
Image shapeChannels(const Image& rgb, int channels, bool ldr);
// The -channels value an image was written with, from its channel names (0: not an RGB render image).
int channelsOf(const Image& img);

// True for a path ending in .exr (any case): the output is float EXR, not 8 bit.
bool isExrPath(const std::string& path);

// Exact text forms: a float as a C99 hex float ("0x1p+0"), and back.
std::string hexFloat(float v);
bool parseHexFloat(const std::string& s, float& v);
// FNV-1a 64-bit of bytes, as 16 hex digits.
std::string hash64(const std::string& bytes);

struct SampleRange {
  uint32_t begin = 0, end = 0;  // samples begin..end-1
};
// "A:B" (0 <= A < B <= 2^24); false when malformed.
bool parseSampleRange(const std::string& s, SampleRange& r);
std::string formatSampleRange(const SampleRange& r);

}  // namespace hf::cli
