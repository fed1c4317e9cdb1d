// Spectral texture loaders: multispectral EXR files and per-band image stacks, into
// hydra_core/shading/spectral_texture.h's SpectralTexture; the "S0.<λ>nm" channel naming.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/shading/spectral_texture.h"

namespace hf {

// Parses a Fichet/pbrt-v4 spectral channel name "S0.<λ>nm" (decimal comma or point); false if the
// name is not one.
bool parseSpectralChannel(const std::string& name, float& lambda);
// Names "S0.<λ>nm" for ascending wavelengths, written so that their alphabetical order (the order
// OpenEXR stores channels in) is the wavelength order: the integer parts zero-padded to a common
// width and, when any wavelength has a fraction, the same number of decimals (decimal comma, as the
// Fichet layout writes it) on all: 95nm, 400nm, 1000nm -> S0.0095nm, S0.0400nm, S0.1000nm.
std::vector<std::string> spectralChannelNames(const std::vector<double>& lambdas);
// True when the OpenEXR (or any OIIO-readable) file has at least one "S0.<λ>nm" channel.
bool hasSpectralChannels(const std::string& path);
// The multispectral EXR loader; bands are found by their names (never by channel position) and
// sorted by wavelength. Fails "loc: path: what is wrong" naming the channel when two channels give
// the same wavelength or a channel starting "S0." is not a valid band name.
std::shared_ptr<SpectralTexture> loadSpectralEXR(const std::string& path, const SourceLoc& loc);
// Per-band images: channel 0 of each file; integer formats decoded with `gamma` (1 = linear),
// float data kept. All images must have the same size; lambdas strictly ascending after sorting.
struct SpectralBandFile {
  float lambda;
  std::string path;
};
std::shared_ptr<SpectralTexture> loadSpectralBands(std::vector<SpectralBandFile> files, float gamma,
                                                   const std::string& name, const SourceLoc& loc);
// Lists the images of a folder whose file names carry a wavelength ("<...><λ>nm<...>.ext", or else
// the last number of the stem); fails when a name has none.
std::vector<SpectralBandFile> listSpectralBandFolder(const std::string& dir, const SourceLoc& loc);

}  // namespace hf
