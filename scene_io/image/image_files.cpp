// Image output and input through OpenImageIO. Writing is atomic (scene_io/image/output_files.h): the
// file is written to a temporary file in the same folder and renamed over <path> only after a
// complete, successful write; on any failure the temporary file is removed, <path> is left as it
// was, and hf::Error is thrown ("path: what is wrong").
#include "scene_io/image/image_files.h"
#include "image_io.h"

#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <memory>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "hydra_core/spectra/color.h"
#include "hydra_core/base/error.h"
#include "output_files.h"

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
  OutputFiles out;
  out.addImage(path, img, gamma);
  out.commit();
}

void writeImageFile(const std::string& file, const std::string& path, const Image& img, float gamma) {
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

  const std::string& tmp = file;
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
}

QuietStderr::QuietStderr() {
  std::fflush(stderr);
  saved_ = ::dup(STDERR_FILENO);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (saved_ < 0 || null < 0 || ::dup2(null, STDERR_FILENO) < 0) {
    if (saved_ >= 0) ::close(saved_);
    saved_ = -1;
  }
  if (null >= 0) ::close(null);
}

QuietStderr::~QuietStderr() {
  if (saved_ < 0) return;
  std::fflush(stderr);
  ::dup2(saved_, STDERR_FILENO);
  ::close(saved_);
}

std::string oneLine(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  std::string out;
  for (char c : s) {
    if (c == '\r') continue;
    if (c == '\n') out += "; ";
    else out += c;
  }
  return out;
}

namespace {

// OpenEXR allocates what a header declares before it reads it (an attribute's value, the chunk
// offset table): a crafted header of a few hundred bytes can ask for gigabytes. The header is walked
// here first, and every declared size must fit in the rest of the file.
class ExrHeaderCheck {
 public:
  ExrHeaderCheck(std::istream& in, uint64_t fileSize, const std::string& path, const SourceLoc& loc)
      : in_(in), size_(fileSize), path_(path), loc_(loc) {}

  void run() {
    uint32_t magic = u32(), version = u32();
    (void)magic;
    const bool tiled = version & 0x200, longNames = version & 0x400, multipart = version & 0x1000;
    maxName_ = longNames ? 255 : 31;
    for (int part = 0;; ++part) {
      uint64_t chunks = 0;
      int64_t xmin = 0, xmax = -1, ymin = 0, ymax = -1;
      int compression = 0;
      bool any = false, deep = false;
      channels_.clear();
      for (;;) {
        std::string name = cstr("attribute name");
        if (name.empty()) break;
        any = true;
        std::string type = cstr("attribute type");
        const int32_t n = int32_t(u32());
        if (n < 0 || uint64_t(n) > size_ - pos_)
          bad("header attribute '" + name + "' (" + type + ") declares " + std::to_string(n) + " bytes, but only " +
              std::to_string(size_ - pos_) + " bytes of the file are left");
        // OpenEXR reads a value of a fixed-size type, and a channel list, by its own layout, not by
        // the declared size: a size that disagrees would put the two walks at different places in
        // the file (and OpenEXR's would go on to allocate what garbage declares). Refused.
        if (const int want = fixedValueSize(type); want > 0 && n != want)
          bad("header attribute '" + name + "' (" + type + ") declares " + std::to_string(n) +
              " bytes, but a " + type + " value is " + std::to_string(want) + " bytes");
        if (name == "dataWindow" && type == "box2i") {
          xmin = int32_t(u32());
          ymin = int32_t(u32());
          xmax = int32_t(u32());
          ymax = int32_t(u32());
        } else if (name == "compression" && type == "compression") {
          compression = byte();
        } else if (name == "chunkCount" && type == "int") {
          chunks = u32();
        } else if (type == "chlist") {
          channelList(name, uint64_t(n));
        } else if (name == "type" && type == "string") {
          std::string value;
          for (int32_t k = 0; k < n; ++k) value += char(byte());
          deep = value.rfind("deep", 0) == 0;
        } else if (type == "stringvector") {
          stringVector(name, uint64_t(n));
        } else if (type == "floatvector" && n % 4) {
          bad("header attribute '" + name + "' (floatvector) declares " + std::to_string(n) +
              " bytes, not a whole number of floats");
        } else if (type == "preview") {
          if (n < 8) bad("header attribute '" + name + "' (preview) declares " + std::to_string(n) + " bytes, less than its 8-byte size");
          const uint64_t w = u32(), h = u32();
          if ((uint64_t(n) - 8) % 4 || w * h != (uint64_t(n) - 8) / 4)  // w * h < 2^64
            bad("header attribute '" + name + "' (preview) of " + std::to_string(w) + "x" + std::to_string(h) +
                " pixels declares " + std::to_string(n) + " bytes");
          skip(uint64_t(n) - 8);
        } else {
          skip(uint64_t(n));
        }
      }
      if (!multipart) {
        // The offset table of a single-part scanline image: one 8-byte offset per block of lines.
        static const int kLines[10] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
        if (!tiled && chunks == 0 && ymax >= ymin && compression >= 0 && compression < 10)
          chunks = uint64_t((ymax - ymin + 1 + kLines[compression] - 1) / kLines[compression]);
        if (chunks * 8 > size_ - pos_)
          bad("the header declares " + std::to_string(chunks) + " chunks, but the file (" + std::to_string(size_) +
              " bytes) cannot hold their offset table (truncated file or a damaged header)");
        if (!deep) pixelData(xmin, xmax, ymin, ymax, compression);
        return;
      }
      if (!any) return;  // an empty header ends the list of parts
      if (!deep) pixelData(xmin, xmax, ymin, ymax, compression);
      (void)part;
    }
  }

 private:
  // The value size of OpenEXR's fixed-size attribute types (0: variable or not a known type).
  static int fixedValueSize(const std::string& t) {
    static const std::pair<const char*, int> kSizes[] = {
        {"box2i", 16},   {"box2f", 16},    {"chromaticities", 32}, {"compression", 1}, {"double", 8},
        {"envmap", 1},   {"float", 4},     {"int", 4},             {"keycode", 28},    {"lineOrder", 1},
        {"m33f", 36},    {"m33d", 72},     {"m44f", 64},           {"m44d", 128},      {"rational", 8},
        {"tiledesc", 9}, {"timecode", 8},  {"v2i", 8},             {"v2f", 8},         {"v2d", 16},
        {"v3i", 12},     {"v3f", 12},      {"v3d", 24},            {"deepImageState", 1}};
    for (const auto& [name, size] : kSizes)
      if (t == name) return size;
    return 0;
  }
  // The pixel data a part's header declares must fit in the rest of the file at the best ratio its
  // compression can reach (OpenEXR sizes its line and chunk buffers from the header: a header of a
  // 948-byte file that declares 3276803x257 pixels made it allocate about 2 GB before it found no
  // data). Generous bounds: none 1, RLE 64 (two bytes for a run of 128), ZIP/ZIPS/PXR24 deflate's
  // 1032 (twice, for the margin), B44/B44A 32 bytes of 16 pixels in 3 (64), PIZ and DWAA/DWAB
  // 65536 (their Huffman run codes and the DC-only blocks of DWA stay far below that).
  void pixelData(int64_t xmin, int64_t xmax, int64_t ymin, int64_t ymax, int compression) {
    static const double kRatio[10] = {1, 64, 2064, 2064, 65536, 2064, 64, 64, 65536, 65536};
    if (xmax < xmin || ymax < ymin || compression < 0 || compression >= 10 || channels_.empty()) return;
    const double w = double(xmax - xmin + 1), h = double(ymax - ymin + 1);
    double bytes = 0;  // a lower bound: whole subsampled pixels only
    for (const Channel& c : channels_)
      bytes += std::floor(w / std::max(1, c.xSampling)) * std::floor(h / std::max(1, c.ySampling)) * c.bytes;
    const double left = double(size_ - pos_);
    if (bytes > left * kRatio[compression]) {
      static const char* kNames[10] = {"none", "RLE", "ZIPS", "ZIP", "PIZ", "PXR24", "B44", "B44A", "DWAA", "DWAB"};
      char b[320];
      std::snprintf(b, sizeof b,
                    "the header declares %.0fx%.0f pixels of %zu channels (%.0f MiB of pixel data), more than the %.0f bytes "
                    "left in the file can hold with %s compression (truncated file or a damaged header)",
                    w, h, channels_.size(), bytes / 1048576.0, left, kNames[compression]);
      bad(b);
    }
  }
  // A channel list as OpenEXR reads it (names and 16-byte records up to an empty name): it must
  // take exactly the declared size. The pixel type and sampling of each channel are kept.
  void channelList(const std::string& name, uint64_t n) {
    const uint64_t start = pos_;
    for (;;) {
      std::string channel;
      for (int c; (c = byte()) != 0;) {
        if (channel.size() >= 255) bad("header attribute '" + name + "' (chlist) has a channel name longer than 255 bytes");
        channel += char(c);
      }
      if (channel.empty()) break;
      const int32_t pixelType = int32_t(u32());
      u32();  // pLinear and reserved bytes
      const int32_t xs = int32_t(u32()), ys = int32_t(u32());
      if (name == "channels") channels_.push_back({pixelType == 1 ? 2 : 4, xs, ys});  // HALF 2 bytes; UINT, FLOAT 4
      if (pos_ - start > n) break;
    }
    if (pos_ - start != n)
      bad("header attribute '" + name + "' (chlist) declares " + std::to_string(n) + " bytes, but its channel list " +
          (pos_ - start > n ? "runs past them" : "takes " + std::to_string(pos_ - start)));
  }
  // A string vector: 4-byte lengths and strings, each inside the declared size.
  void stringVector(const std::string& name, uint64_t n) {
    uint64_t used = 0;
    while (used < n) {
      if (n - used < 4) bad("header attribute '" + name + "' (stringvector) ends inside a string length");
      const int32_t len = int32_t(u32());
      used += 4;
      if (len < 0 || uint64_t(len) > n - used)
        bad("header attribute '" + name + "' (stringvector) holds a string of " + std::to_string(len) + " bytes, but only " +
            std::to_string(n - used) + " bytes of the attribute are left");
      skip(uint64_t(len));
      used += uint64_t(len);
    }
  }
  [[noreturn]] void bad(const std::string& what) { fail(loc_, path_ + ": " + what); }
  int byte() {
    const int c = in_.get();
    if (c == std::char_traits<char>::eof()) bad("the EXR header is truncated");
    ++pos_;
    return c;
  }
  uint32_t u32() {
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= uint32_t(byte()) << (8 * k);
    return v;
  }
  std::string cstr(const char* what) {
    std::string s;
    for (int c; (c = byte()) != 0;) {
      if (int(s.size()) >= maxName_)
        bad(std::string("the EXR header has an ") + what + " longer than " + std::to_string(maxName_) + " bytes");
      s += char(c);
    }
    return s;
  }
  void skip(uint64_t n) {
    in_.seekg(std::streamoff(n), std::ios::cur);
    pos_ += n;
    if (!in_) bad("the EXR header is truncated");
  }

  struct Channel {
    int bytes, xSampling, ySampling;
  };
  std::istream& in_;
  std::vector<Channel> channels_;
  uint64_t size_, pos_ = 0;
  int maxName_ = 31;
  const std::string& path_;
  const SourceLoc& loc_;
};

}  // namespace

void checkImageFile(const std::string& path, const SourceLoc& loc) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(loc, path + ": is a folder, not an image file");
  // An OpenEXR file (by its magic number, whatever its name): its header's sizes must fit the file.
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  if (!in.read(magic, 4) || std::memcmp(magic, "\x76\x2f\x31\x01", 4) != 0) return;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return;
  in.seekg(0);
  ExrHeaderCheck(in, uint64_t(size), path, loc).run();
}

std::vector<float> readPixels(OIIO::ImageInput& in, const std::string& path, const SourceLoc& loc) {
  const OIIO::ImageSpec& spec = in.spec();
  const int64_t w = spec.width, h = spec.height, nc = spec.nchannels;
  if (w <= 0 || h <= 0 || nc <= 0)
    fail(loc, path + ": image has no pixels (" + std::to_string(w) + "x" + std::to_string(h) + ", " +
                  std::to_string(nc) + " channels)");
  if (spec.depth > 1) fail(loc, path + ": volume images (depth " + std::to_string(spec.depth) + ") are not supported");
  if (spec.deep) fail(loc, path + ": deep images are not supported");
  const double bytes = double(w) * double(h) * double(nc) * sizeof(float);
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && pageSize > 0 && bytes > double(pages) * double(pageSize)) {
    char b[160];
    std::snprintf(b, sizeof b, " (%.0f MiB as float), more than this machine's memory (%.0f MiB)", bytes / 1048576.0,
                  double(pages) * double(pageSize) / 1048576.0);
    fail(loc, path + ": image header declares " + std::to_string(w) + "x" + std::to_string(h) + " pixels x " +
                  std::to_string(nc) + " channels" + b);
  }
  // Strips of about 16 MiB (whole rows of tiles for a tiled file); the buffer grows with the data read.
  const int64_t rowFloats = w * nc;
  int64_t rows = std::max<int64_t>(1, (int64_t(16) << 20) / (rowFloats * int64_t(sizeof(float))));
  if (spec.tile_width > 0 && spec.tile_height > 0) rows = std::max<int64_t>(1, rows / spec.tile_height) * spec.tile_height;
  else if (rows >= 32) rows -= rows % 32;
  // The buffer grows with the data read (its pages are touched strip by strip), reserved once at
  // the declared size (checked against the machine's memory above) so that growing never copies.
  std::vector<float> px;
  px.reserve(size_t(h * rowFloats));
  for (int64_t y0 = 0; y0 < h; y0 += rows) {
    const int64_t y1 = std::min(h, y0 + rows);
    px.resize(size_t(y1 * rowFloats));
    float* dst = px.data() + y0 * rowFloats;
    const int ya = int(spec.y + y0), yb = int(spec.y + y1);
    const bool ok = spec.tile_width > 0
                        ? in.read_tiles(0, 0, spec.x, spec.x + int(w), ya, yb, spec.z, spec.z + 1, 0, int(nc),
                                        OIIO::TypeDesc::FLOAT, dst)
                        : in.read_scanlines(0, 0, ya, yb, spec.z, 0, int(nc), OIIO::TypeDesc::FLOAT, dst);
    if (!ok) fail(loc, path + ": cannot read image (" + oneLine(in.geterror()) + ")");
  }
  return px;
}

// Float pixels as stored. EXR (float/half) is returned as is, with channel names and string
// attributes; integer formats (PNG, JPEG, ...) are decoded from sRGB to linear (alpha linear).
Image readImage(const std::string& path) {
  checkImageFile(path);
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) fail(path + ": cannot open image (" + oneLine(OIIO::geterror()) + ")");
  const OIIO::ImageSpec& spec = in->spec();
  Image img;
  img.data = readPixels(*in, path, SourceLoc{});
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.nchannels;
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
