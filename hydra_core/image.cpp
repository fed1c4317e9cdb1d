// Image output and input through OpenImageIO. Writing is atomic: the file is written to
// "<path>.tmp-<pid>" in the same folder and renamed over <path> only after a complete, successful
// write; on any failure the temporary file is removed, <path> is left as it was, and hf::Error is
// thrown ("path: what is wrong").
#include "image.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "color.h"
#include "error.h"
#include "interrupt.h"

namespace hf {

namespace {

std::string lowerExt(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = char(std::tolower((unsigned char)c));
  return e;
}

std::vector<std::string> defaultNames(int n) {
  static const char* rgba[] = {"R", "G", "B", "A"};
  std::vector<std::string> v;
  if (n == 1) {
    v.emplace_back(1, 'Y');
    return v;
  }
  for (int i = 0; i < n; ++i) {
    std::string name = n <= 4 ? rgba[i] : "c";
    if (n > 4) name.append(std::to_string(i));
    v.push_back(name);
  }
  return v;
}

inline float finiteOr0(float v) { return std::isfinite(v) ? v : 0.0f; }

}  // namespace

void writeImage(const std::string& path, const Image& img, float gamma) {
  if (img.width <= 0 || img.height <= 0 || img.channels <= 0)
    fail(path + ": cannot write an empty image (" + std::to_string(img.width) + "x" + std::to_string(img.height) + "x" +
         std::to_string(img.channels) + ")");
  if (img.data.size() != size_t(img.width) * img.height * img.channels)
    fail(path + ": image data has " + std::to_string(img.data.size()) + " floats, expected " +
         std::to_string(size_t(img.width) * img.height * img.channels));
  const std::string ext = lowerExt(path);
  const bool exr = ext == ".exr";
  std::string format;
  if (exr)
    format = "openexr";
  else if (ext == ".png")
    format = "png";
  else if (ext == ".jpg" || ext == ".jpeg")
    format = "jpeg";
  else if (ext == ".bmp")
    format = "bmp";
  else
    fail(path + ": unknown image format '" + ext + "' (use .exr, .png, .jpg or .bmp)");

  OIIO::ImageSpec spec;
  std::vector<float> fdata;
  std::vector<unsigned char> bdata;
  if (exr) {
    spec = OIIO::ImageSpec(img.width, img.height, img.channels, OIIO::TypeDesc::FLOAT);
    spec.channelnames = img.channelNames.size() == size_t(img.channels) ? img.channelNames : defaultNames(img.channels);
    spec.alpha_channel = -1;
    for (int c = 0; c < img.channels; ++c)
      if (spec.channelnames[c] == "A") spec.alpha_channel = c;
    for (const auto& kv : img.attributes) spec.attribute(kv.first, kv.second);
    spec.attribute("compression", "zip");
    fdata.resize(img.data.size());
    for (size_t i = 0; i < fdata.size(); ++i) fdata[i] = finiteOr0(img.data[i]);
  } else {
    spec = OIIO::ImageSpec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
    if (format == "jpeg") spec.attribute("CompressionQuality", 95);
    bdata.resize(size_t(img.width) * img.height * 3);
    for (size_t p = 0; p < size_t(img.width) * img.height; ++p)
      for (int c = 0; c < 3; ++c) {
        float v = finiteOr0(img.data[p * img.channels + std::min(c, img.channels - 1)]);
        v = clampv(v, 0.0f, 1.0f);
        v = gamma > 0 ? std::pow(v, 1.0f / gamma) : srgbEncode(v);
        bdata[p * 3 + c] = (unsigned char)std::lround(clampv(v, 0.0f, 1.0f) * 255.0f);
      }
  }

  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  // An immediate exit (second interrupt, interrupt.h) removes the temporary file.
  struct TempSlot {
    int slot;
    ~TempSlot() { interrupt::unregisterTempFile(slot); }
  } tempSlot{interrupt::registerTempFile(tmp)};
  auto cleanup = [&] {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
  };
  auto out = OIIO::ImageOutput::create(format);
  if (!out) fail(path + ": no OpenImageIO writer for " + format + " (" + OIIO::geterror() + ")");
  if (!out->open(tmp, spec)) {
    std::string e = out->geterror();
    cleanup();
    fail(path + ": cannot write image: " + e);
  }
  bool ok = exr ? out->write_image(OIIO::TypeDesc::FLOAT, fdata.data())
                : out->write_image(OIIO::TypeDesc::UINT8, bdata.data());
  std::string err = ok ? std::string() : out->geterror();
  if (!out->close()) {
    if (ok) err = out->geterror();
    ok = false;
  }
  out.reset();
  if (!ok) {
    cleanup();
    fail(path + ": cannot write image: " + err);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    cleanup();
    fail(path + ": cannot replace the file: " + ec.message());
  }
}

// Float pixels as stored. EXR (float/half) is returned as is, with channel names and string
// attributes; integer formats (PNG, JPEG, ...) are decoded from sRGB to linear (alpha linear).
Image readImage(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) fail(path + ": cannot open image (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  Image img(spec.width, spec.height, spec.nchannels);
  if (img.width <= 0 || img.height <= 0 || img.channels <= 0) fail(path + ": image has no pixels");
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.data.data()))
    fail(path + ": cannot read image (" + in->geterror() + ")");
  img.channelNames = spec.channelnames;
  for (const auto& a : spec.extra_attribs)
    if (a.type() == OIIO::TypeDesc::STRING) img.attributes.emplace_back(a.name().string(), a.get_string());
  if (!spec.format.is_floating_point()) {
    for (size_t p = 0; p < size_t(img.width) * img.height; ++p)
      for (int c = 0; c < img.channels; ++c)
        if (c != spec.alpha_channel && !(img.channels == 4 && c == 3) && !(img.channels == 2 && c == 1))
          img.data[p * img.channels + c] = srgbDecode(img.data[p * img.channels + c]);
  }
  in->close();
  return img;
}

}  // namespace hf
