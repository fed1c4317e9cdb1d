// `hydra-fourier compare A B [--json] [--heatmap out.png] [--heatmap-max DE] [--crop x0 y0 x1 y1]`
// `hydra-fourier compare A B --exact`: bit-for-bit equality of every channel (but the exact-sum
// layer); exit 0 when identical, 1 when not.
// Colour difference of two renders (metrics defined in hydra_core/film/image_metrics.h and
// docs/fourier.md). Exit code 0 on success, 1 on an error (unreadable file, size mismatch, ...),
// 2 on a usage error.
#include <cctype>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "hydra_core/base/error.h"
#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "hydra_core/film/image_metrics.h"
#include "tools/args.h"
#include "tools/command.h"

namespace hf {
namespace {

const char* kUsage =
    "usage: hydra-fourier compare A.exr B.exr [--json] [--heatmap out.png] [--heatmap-max DE]\n"
    "                             [--crop x0 y0 x1 y1] [--fit] [--block N] [--gamma-a G] [--gamma-b G]\n"
    "                             [--furnace N] [--side-by-side out.png]\n"
    "  Per pixel: linear sRGB clamped to [0,1] -> XYZ -> CIELAB (D65); reports mean/max CIE76 dE,\n"
    "  RMSE and PSNR (MSE over pixels and 3 channels, MAX = 1). --crop compares the pixel rectangle\n"
    "  [x0,x1) x [y0,y1). --heatmap writes dE as a colour ramp (black 0 .. red >= DE, default 10).\n"
    "  --fit: when one image is an integer multiple of the other's size, it is box-filtered down first.\n"
    "  --block N: also the mean dE76 of N x N pixel block averages and the per-channel ratio of the\n"
    "  image means (A / B), both of the clamped values. --gamma-a/-b G: an 8-bit A/B (png, jpg, bmp)\n"
    "  was written with the power curve 1/G (e.g. HydraCore2's tmGamma 2.2), not the sRGB curve.\n"
    "  --furnace N: also the white-furnace deviation of each image: the N x N tile whose mean\n"
    "  luminance deviates most from the corner tiles' (the background), as a signed fraction.\n"
    "  --side-by-side writes [A | B] as compared after --fit (the whole images, --crop aside).\n"
    "  Always reported too: the per-channel ratio of the image means without clamping (A / B) and how\n"
    "  many pixels of each image have a channel outside [0,1] (what the clamped metrics do not see).\n"
    "  Thresholds: --max-de D (mean dE76), --min-psnr P (dB), --max-bias F (largest |unclamped mean\n"
    "  ratio - 1| over the channels): exit status 3 when one is broken (each named), 0 when all hold.\n"
    "       hydra-fourier compare A.exr B.exr --exact\n"
    "  Bit-for-bit equality of all channels by name (the exact-sum layer hf_sum.* is left out);\n"
    "  exit status 0 when identical, 1 when they differ.\n"
    "Exit status: 0 done (and every threshold holds), 1 error (unreadable file, size mismatch; with\n"
    "--exact: the images differ), 2 usage error, 3 a threshold is broken.\n";

bool eightBit(const std::string& path) {
  std::string e = path.size() > 4 ? path.substr(path.size() - 4) : path;
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e == ".png" || e == ".jpg" || e == "jpeg" || e == ".bmp";
}

// --exact: the channels of both images (by name, hf_sum.* left out) compared bit for bit.
int compareExact(const std::string& a, const std::string& b) {
  Image ia = readImage(a), ib = readImage(b);
  auto visible = [](const Image& img) {
    std::vector<std::pair<std::string, int>> v;
    for (int c = 0; c < img.channels; ++c) {
      const std::string n = c < int(img.channelNames.size()) ? img.channelNames[c] : std::to_string(c);
      if (n.rfind("hf_sum.", 0) != 0) v.emplace_back(n, c);
    }
    std::sort(v.begin(), v.end());
    return v;
  };
  auto ca = visible(ia), cb = visible(ib);
  if (ia.width != ib.width || ia.height != ib.height) {
    std::printf("differ: %s is %dx%d, %s is %dx%d\n", a.c_str(), ia.width, ia.height, b.c_str(), ib.width, ib.height);
    return 1;
  }
  std::vector<std::string> na, nb;
  for (auto& x : ca) na.push_back(x.first);
  for (auto& x : cb) nb.push_back(x.first);
  if (na != nb) {
    std::printf("differ: channels %s vs %s\n", joinNames(na).c_str(), joinNames(nb).c_str());
    return 1;
  }
  size_t differ = 0, total = 0;
  std::string first;
  for (size_t k = 0; k < ca.size(); ++k)
    for (size_t p = 0; p < size_t(ia.width) * ia.height; ++p) {
      const float va = ia.data[p * ia.channels + ca[k].second], vb = ib.data[p * ib.channels + cb[k].second];
      ++total;
      if (std::memcmp(&va, &vb, sizeof va) != 0) {
        if (!differ) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "first at pixel (%zu, %zu) channel %s: %.9g vs %.9g", p % ia.width,
                        p / ia.width, ca[k].first.c_str(), va, vb);
          first = buf;
        }
        ++differ;
      }
    }
  if (differ) {
    std::printf("differ: %zu of %zu values (%s)\n", differ, total, first.c_str());
    return 1;
  }
  std::printf("identical: %zu values in %zu channels (%s), %dx%d\n", total, ca.size(), joinNames(na).c_str(), ia.width,
              ia.height);
  return 0;
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if ((unsigned char)c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

// Per-channel means of the first 3 channels over the crop (or the whole image), without clamping,
// and the number of pixels with a channel outside [0, 1].
struct UnclampedStats {
  double mean[3] = {0, 0, 0};
  size_t outside = 0;
};
UnclampedStats unclampedStats(const Image& img, const CropRect& crop) {
  UnclampedStats st;
  const int x0 = crop.enabled ? crop.x0 : 0, y0 = crop.enabled ? crop.y0 : 0;
  const int x1 = crop.enabled ? crop.x1 : img.width, y1 = crop.enabled ? crop.y1 : img.height;
  const int nc = std::min(img.channels, 3);
  size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x, ++n) {
      const float* p = img.at(x, y);
      bool out = false;
      for (int c = 0; c < 3; ++c) {
        const float v = p[c < nc ? c : 0];
        st.mean[c] += v;
        out = out || v < 0.0f || v > 1.0f;
      }
      st.outside += out;
    }
  for (double& m : st.mean) m = n ? m / double(n) : 0.0;
  return st;
}

bool parseNumber(const char* s, double& out) {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end && !*end && end != s && std::isfinite(out);
}

bool parseInt(const char* s, int& out) {
  char* end = nullptr;
  long v = std::strtol(s, &end, 10);
  if (!end || *end || end == s) return false;
  out = int(v);
  return true;
}

class CompareCommand : public Command {
 public:
  int run(int argc, char** argv) override {
    std::string a, b, heatmap, sideBySidePath;
    bool json = false, fit = false, exact = false;
    float heatMax = 10.0f, gammaA = 0, gammaB = 0;
    int block = 0, furnace = 0;
    double maxDE = -1, minPSNR = -1e300, maxBias = -1;
    CropRect crop;
    using Values = cli::CommandArgs::Values;
    cli::CommandArgs args("hydra-fourier compare", kUsage);
    // A reader of one number into `x`: "" when ok(x), else the message.
    auto number = [](double& x, std::function<bool(double)> ok, std::string message) {
      return [&x, ok, message](const std::string& flag, const Values& v) {
        return parseNumber(v[0].c_str(), x) && ok(x) ? std::string() : flag + message;
      };
    };
    auto positiveInt = [](int& x) {
      return [&x](const std::string& flag, const Values& v) {
        return parseInt(v[0].c_str(), x) && x >= 1 ? std::string() : flag + " needs a positive integer";
      };
    };
    auto positiveFloat = [](float& x) {
      return [&x](const std::string& flag, const Values& v) {
        char* end = nullptr;
        x = std::strtof(v[0].c_str(), &end);
        return !end || *end || !(x > 0) ? flag + " needs a positive number" : std::string();
      };
    };
    auto nonNegative = [](double x) { return x >= 0; };
    args.flag({"--json"}, json)
        .flag({"--exact"}, exact)
        .text({"--heatmap"}, heatmap)
        .option({"--heatmap-max"}, 1, positiveFloat(heatMax))
        .option({"--crop"}, 4,
                [&](const std::string&, const Values& v) {
                  crop.enabled = true;
                  if (!parseInt(v[0].c_str(), crop.x0) || !parseInt(v[1].c_str(), crop.y0) ||
                      !parseInt(v[2].c_str(), crop.x1) || !parseInt(v[3].c_str(), crop.y1))
                    return std::string("--crop needs four integers x0 y0 x1 y1");
                  return std::string();
                })
        .option({"--max-de", "--max-dE"}, 1, number(maxDE, nonNegative, " needs a number >= 0"))
        .option({"--min-psnr"}, 1, number(minPSNR, [](double) { return true; }, " needs a number (dB)"))
        .option({"--max-bias"}, 1, number(maxBias, nonNegative, " needs a number >= 0"))
        .flag({"--fit"}, fit)
        .option({"--block"}, 1, positiveInt(block))
        .option({"--gamma-a"}, 1, positiveFloat(gammaA))
        .option({"--gamma-b"}, 1, positiveFloat(gammaB))
        .option({"--furnace"}, 1, positiveInt(furnace))
        .text({"--side-by-side"}, sideBySidePath)
        .positional(a)
        .positional(b)
        .extraArgument([](const std::string&) { return "too many file names"; });
    if (auto status = args.parse(argc, argv)) return *status;
    if (b.empty()) return args.usageError("two images are needed");
    if (!heatmap.empty()) {
      std::string ext = std::filesystem::path(heatmap).extension().string();
      for (char& c : ext) c = char(std::tolower((unsigned char)c));
      if (ext != ".png" && ext != ".exr" && ext != ".jpg" && ext != ".jpeg" && ext != ".bmp")
        return args.usageError("--heatmap '" + heatmap + "': unknown image format '" + ext + "'; use .png, .exr, .jpg or .bmp");
    }
    try {
      if (exact) return compareExact(a, b);
      Image ia = readImage(a), ib = readImage(b);
      if (gammaA > 0 && eightBit(a)) redecodeGamma(ia, gammaA);
      if (gammaB > 0 && eightBit(b)) redecodeGamma(ib, gammaB);
      if (fit && (ia.width != ib.width || ia.height != ib.height)) {
        Image& big = ia.width > ib.width ? ia : ib;
        const Image& small = ia.width > ib.width ? ib : ia;
        if (small.width > 0 && big.width % small.width == 0 && big.width / small.width * small.height == big.height)
          big = boxDownsample(big, big.width / small.width);
        else
          fail(a + " vs " + b + ": sizes " + std::to_string(ia.width) + "x" + std::to_string(ia.height) + " and " +
               std::to_string(ib.width) + "x" + std::to_string(ib.height) + " are not integer multiples (--fit)");
      }
      if (!sideBySidePath.empty()) writeImage(sideBySidePath, sideBySide(ia, ib));
      CompareResult r;
      try {
        r = compareImages(ia, ib, crop);
      } catch (const Error& e) {
        fail(a + " vs " + b + ": " + e.what());
      }
      if (!heatmap.empty()) writeImage(heatmap, deltaEHeatmap(r.deltaE, heatMax));
      BlockCompareResult br;
      if (block > 0) {
        Image ca = ia, cb = ib;
        if (crop.enabled) {
          auto cut = [&](const Image& src) {
            Image o(crop.x1 - crop.x0, crop.y1 - crop.y0, src.channels);
            for (int y = 0; y < o.height; ++y)
              for (int x = 0; x < o.width; ++x)
                for (int c = 0; c < src.channels; ++c) o.at(x, y)[c] = src.at(crop.x0 + x, crop.y0 + y)[c];
            return o;
          };
          ca = cut(ia);
          cb = cut(ib);
        }
        br = blockCompare(ca, cb, block);
      }
      const UnclampedStats ua = unclampedStats(ia, crop), ub = unclampedStats(ib, crop);
      double ratio[3];
      for (int c = 0; c < 3; ++c)
        ratio[c] = ub.mean[c] != 0 ? ua.mean[c] / ub.mean[c] : (ua.mean[c] == 0 ? 1.0 : INFINITY);
      // Thresholds: each broken one named.
      std::vector<std::string> broken;
      char tb[160];
      if (maxDE >= 0 && !(r.meanDeltaE <= maxDE)) {
        std::snprintf(tb, sizeof tb, "mean dE76 %.4f > --max-de %g", r.meanDeltaE, maxDE);
        broken.push_back(tb);
      }
      if (minPSNR > -1e300 && !(r.psnr >= minPSNR)) {
        std::snprintf(tb, sizeof tb, "PSNR %.2f dB < --min-psnr %g", r.psnr, minPSNR);
        broken.push_back(tb);
      }
      if (maxBias >= 0)
        for (int c = 0; c < 3; ++c)
          if (!(std::fabs(ratio[c] - 1.0) <= maxBias)) {
            std::snprintf(tb, sizeof tb, "channel %c mean ratio %.4f: |ratio - 1| > --max-bias %g", "RGB"[c],
                          ratio[c], maxBias);
            broken.push_back(tb);
          }
      const bool thresholds = maxDE >= 0 || minPSNR > -1e300 || maxBias >= 0;
      FurnaceResult fa, fb;
      if (furnace > 0) {
        fa = furnaceDeviation(ia, furnace);
        fb = furnaceDeviation(ib, furnace);
      }
      if (json) {
        std::printf("{\"a\": %s, \"b\": %s, \"width\": %d, \"height\": %d, \"pixels\": %zu, ", jsonString(a).c_str(),
                    jsonString(b).c_str(), r.width, r.height, r.pixels);
        if (crop.enabled) std::printf("\"crop\": [%d, %d, %d, %d], ", crop.x0, crop.y0, crop.x1, crop.y1);
        std::printf("\"mean_delta_e\": %.6g, \"max_delta_e\": %.6g, \"max_delta_e_at\": [%d, %d], \"rmse\": %.6g, ",
                    r.meanDeltaE, r.maxDeltaE, r.maxX, r.maxY, r.rmse);
        if (std::isfinite(r.psnr))
          std::printf("\"psnr\": %.6g", r.psnr);
        else
          std::printf("\"psnr\": null");
        if (!heatmap.empty()) std::printf(", \"heatmap\": %s", jsonString(heatmap).c_str());
        if (block > 0) {
          std::printf(", \"block\": %d, \"block_delta_e\": %.6g, \"block_delta_e_max\": %.6g, \"mean_ratio\": [", block,
                      br.meanBlockDeltaE, br.maxBlockDeltaE);
          for (int c = 0; c < 3; ++c) {
            if (std::isfinite(br.ratio[c]))
              std::printf("%s%.6g", c ? ", " : "", br.ratio[c]);
            else
              std::printf("%snull", c ? ", " : "");
          }
          std::printf("], \"mean_a\": [%.6g, %.6g, %.6g], \"mean_b\": [%.6g, %.6g, %.6g]", br.meanA[0], br.meanA[1],
                      br.meanA[2], br.meanB[0], br.meanB[1], br.meanB[2]);
        }
        if (furnace > 0)
          std::printf(", \"furnace_block\": %d, \"furnace_a\": %.6g, \"furnace_b\": %.6g, \"furnace_background_a\": %.6g, "
                      "\"furnace_background_b\": %.6g",
                      furnace, fa.worst, fb.worst, fa.background, fb.background);
        std::printf(", \"mean_ratio_unclamped\": [%.6g, %.6g, %.6g], \"outside_01_pixels_a\": %zu, "
                    "\"outside_01_pixels_b\": %zu",
                    ratio[0], ratio[1], ratio[2], ua.outside, ub.outside);
        if (thresholds) {
          std::printf(", \"pass\": %s, \"broken\": [", broken.empty() ? "true" : "false");
          for (size_t k = 0; k < broken.size(); ++k) std::printf("%s%s", k ? ", " : "", jsonString(broken[k]).c_str());
          std::printf("]");
        }
        std::printf("}\n");
      } else {
        std::printf("%s vs %s: %dx%d pixels", a.c_str(), b.c_str(), r.width, r.height);
        if (crop.enabled) std::printf(" (crop %d %d %d %d)", crop.x0, crop.y0, crop.x1, crop.y1);
        std::printf("\n  mean dE76  %.4f\n  max dE76   %.4f at (%d, %d)\n  RMSE       %.6f\n", r.meanDeltaE, r.maxDeltaE,
                    r.maxX, r.maxY, r.rmse);
        if (std::isfinite(r.psnr))
          std::printf("  PSNR       %.2f dB\n", r.psnr);
        else
          std::printf("  PSNR       inf (identical)\n");
        if (!heatmap.empty()) std::printf("  heat map   %s (red >= %g dE)\n", heatmap.c_str(), heatMax);
        if (block > 0)
          std::printf("  block dE76 %.4f (mean of %dx%d blocks; max %.4f)\n  mean ratio %.4f %.4f %.4f (A / B per channel)\n",
                      br.meanBlockDeltaE, block, block, br.maxBlockDeltaE, br.ratio[0], br.ratio[1], br.ratio[2]);
        if (furnace > 0)
          std::printf("  furnace    A %+.4f at (%d, %d), B %+.4f at (%d, %d) (worst %dx%d tile / corner background - 1)\n",
                      fa.worst, fa.worstX, fa.worstY, fb.worst, fb.worstX, fb.worstY, furnace, furnace);
        if (!sideBySidePath.empty()) std::printf("  side by side %s\n", sideBySidePath.c_str());
        std::printf("  unclamped  mean ratio %.4f %.4f %.4f (A / B per channel, no clamping)\n", ratio[0], ratio[1],
                    ratio[2]);
        if (ua.outside || ub.outside)
          std::printf("  clamped    %zu pixels of A and %zu of B have a channel outside [0, 1]: dE, RMSE and PSNR see "
                      "them clamped\n",
                      ua.outside, ub.outside);
        for (const std::string& why : broken) std::printf("FAIL: %s\n", why.c_str());
        if (thresholds && broken.empty()) std::printf("pass: every threshold holds\n");
      }
      return broken.empty() ? 0 : 3;
    } catch (const Error& e) {
      std::fprintf(stderr, "hydra-fourier compare: %s\n", e.what());
      return 1;
    }
  }
};

}  // namespace

HF_REGISTER_COMMAND(CompareCommand, "compare", "colour difference of two images (mean/max dE76, block dE, PSNR, RMSE, heat map)");

}  // namespace hf
