// Pixel reading shared by the OpenImageIO-based readers (image.cpp, texture.cpp, spectral_texture.cpp).
#pragma once
#include <OpenImageIO/imageio.h>

#include <string>
#include <vector>

#include "hydra_core/base/error.h"

namespace hf {

// Every pixel of the opened image (subimage 0) as float, channel-interleaved, row 0 first. Read in
// strips of rows (rows of tiles for tiled files) into a buffer that grows with the data actually
// read: a header that promises more pixels than the file holds fails at the first missing strip,
// without allocating what it promised. Refused before reading: no pixels, volume or deep images,
// and more pixel data than the machine's memory. Fails "loc: path: what is wrong".
std::vector<float> readPixels(OIIO::ImageInput& in, const std::string& path, const SourceLoc& loc);

}  // namespace hf
