// hydra-fourier merge A.exr B.exr ... -out C.exr
// Merges renders of the same scene made with different seeds or sample ranges (--spp-range) into
// one, weighted by their sample counts (docs/cli.md, "Split renders and merging"):
//  * RGB render EXRs and coefficient EXRs (<out>.coeffs.exr; convert the result by any colour
//    method afterwards);
//  * when every input carries the exact-sum layer (parts rendered with --spp-range), the merge adds
//    the exact per-pixel sums: the parts of a split render give, bit for bit, the image the unsplit
//    render writes; otherwise the images are averaged weighted by their spp (in double), which is
//    the same estimate up to float rounding, and a note says so;
//  * refuses files of different scenes, sizes, channels, integrators/films, exposures, M+1 or
//    conventions, and files that hold the same samples twice (same seed, overlapping ranges).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/film/film.h"
#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "tools/args.h"
#include "tools/command.h"
#include "integrators/fourier_common.h"
#include "render_output.h"

namespace hf {
namespace {

using cli::Attributes;
using cli::findAttribute;

const char* kUsage =
    "usage: hydra-fourier merge A.exr B.exr ... -out C.exr [--quiet]\n"
    "  Merges renders of one scene (other seeds or --spp-range parts), weighted by their samples per\n"
    "  pixel. RGB render EXRs or coefficient EXRs (.coeffs.exr). Parts with exact sums (--spp-range)\n"
    "  merge bit for bit into the unsplit render's image.\n";

struct Input {
  std::string path;
  bool coefficients = false;
  Image img;                       // RGB: the file; coefficients: the visible channels only
  fourier::CoeffFramebuffer coeff;  // coefficient inputs
  Attributes attrs;
  bool hasSums = false;
  SampleFilm sums;
  uint64_t spp = 0;
  std::string seed;
  std::vector<cli::SampleRange> ranges;
  std::string partial = "no";
};

std::string attr(const Input& in, const char* name) {
  const std::string* v = findAttribute(in.attrs, name);
  return v ? *v : std::string();
}

// "0:256" or "0:256,512:768".
bool parseRanges(const std::string& s, std::vector<cli::SampleRange>& out) {
  size_t at = 0;
  while (at <= s.size()) {
    size_t comma = s.find(',', at);
    std::string part = s.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    cli::SampleRange r;
    if (!cli::parseSampleRange(part, r)) return false;
    out.push_back(r);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return !out.empty();
}

std::string formatRanges(std::vector<cli::SampleRange> r) {
  std::sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.begin < b.begin; });
  std::vector<cli::SampleRange> m;
  for (const auto& x : r)
    if (!m.empty() && m.back().end == x.begin) m.back().end = x.end;
    else m.push_back(x);
  std::string s;
  for (const auto& x : m) s += (s.empty() ? "" : ",") + cli::formatSampleRange(x);
  return s;
}

Input readInput(const std::string& path) {
  Input in;
  in.path = path;
  Image raw = readImage(path);
  bool coeff = findAttribute(raw.attributes, kCoeffAttrCount) != nullptr, spectral = false;
  int visible = 0;
  for (const auto& n : raw.channelNames) {
    if (isSumLayerChannel(n)) continue;
    ++visible;
    if (n.rfind("S0.", 0) == 0) spectral = true;
  }
  if (spectral)
    fail(path + ": a spectral EXR (S0.<wavelength>nm bands) is not merged; merge the .coeffs.exr files (exact) "
         "and write the spectral bands from the result");
  if (!coeff) {
    // Coefficient images made by other tools: every visible channel named c<k>.
    bool all = visible > 0;
    for (const auto& n : raw.channelNames)
      if (!isSumLayerChannel(n)) all &= parseCoefficientChannel(n) >= 0;
    coeff = all;
  }
  in.coefficients = coeff;
  if (coeff) {
    CoefficientImage ci = readCoefficientExr(path);  // checks the channels, M+1 and the convention
    in.coeff = std::move(ci.fb);
    in.attrs = std::move(ci.attributes);
    in.hasSums = ci.hasSums;
    in.sums = std::move(ci.sums);
  } else {
    const int ch = cli::channelsOf(raw);
    if (ch == 0)
      fail(path + ": neither a render image (channels R, G, B [A] or Y) nor a coefficient image (c00..cMM); it has " +
           joinNames(raw.channelNames));
    in.attrs = raw.attributes;
    in.hasSums = readSumLayer(raw, {"R", "G", "B"}, path, in.sums);
    // The visible channels, in the file's order (the sum layer left out).
    std::vector<int> keep;
    for (int c = 0; c < raw.channels; ++c)
      if (!isSumLayerChannel(raw.channelNames[c])) keep.push_back(c);
    in.img = Image(raw.width, raw.height, int(keep.size()));
    for (int c : keep) in.img.channelNames.push_back(raw.channelNames[c]);
    for (size_t p = 0; p < size_t(raw.width) * raw.height; ++p)
      for (size_t k = 0; k < keep.size(); ++k) in.img.data[p * keep.size() + k] = raw.data[p * raw.channels + keep[k]];
  }
  const std::string spp = attr(in, cli::kAttrSpp);
  char* end = nullptr;
  in.spp = spp.empty() ? 0 : std::strtoull(spp.c_str(), &end, 10);
  if (spp.empty() || *end != '\0' || in.spp == 0)
    fail(path + ": no sample count (header attribute " + cli::kAttrSpp +
         "): not a hydra-fourier render, its weight in a merge is unknown");
  in.seed = attr(in, cli::kAttrSeed);
  const std::string range = attr(in, cli::kAttrSppRange);
  if (!range.empty() && !parseRanges(range, in.ranges))
    fail(path + ": header attribute " + std::string(cli::kAttrSppRange) + " = '" + range + "' is not A:B[,C:D...]");
  const std::string partial = attr(in, cli::kAttrPartial);
  if (!partial.empty()) in.partial = partial;
  return in;
}

int width(const Input& in) { return in.coefficients ? in.coeff.width() : in.img.width; }
int height(const Input& in) { return in.coefficients ? in.coeff.height() : in.img.height; }

// Refuses inputs that are not parts of one render.
void checkCompatible(const std::vector<Input>& ins) {
  const Input& a = ins[0];
  for (size_t i = 1; i < ins.size(); ++i) {
    const Input& b = ins[i];
    const std::string pair = a.path + " and " + b.path;
    if (a.coefficients != b.coefficients)
      fail(pair + ": " + (a.coefficients ? a.path : b.path) + " is a coefficient image, " +
           (a.coefficients ? b.path : a.path) + " an RGB image");
    if (width(a) != width(b) || height(a) != height(b))
      fail(pair + " differ in size: " + std::to_string(width(a)) + "x" + std::to_string(height(a)) + " vs " +
           std::to_string(width(b)) + "x" + std::to_string(height(b)));
    if (a.coefficients && a.coeff.size() != b.coeff.size())
      fail(pair + " differ in M+1: " + std::to_string(a.coeff.size()) + " vs " + std::to_string(b.coeff.size()));
    if (!a.coefficients && a.img.channelNames != b.img.channelNames)
      fail(pair + " differ in channels: " + joinNames(a.img.channelNames) + " vs " + joinNames(b.img.channelNames));
    const std::string ha = attr(a, cli::kAttrSceneHash), hb = attr(b, cli::kAttrSceneHash);
    const std::string sa = attr(a, cli::kAttrScene), sb = attr(b, cli::kAttrScene);
    if ((!ha.empty() && !hb.empty() && ha != hb) || ((ha.empty() || hb.empty()) && sa != sb))
      fail(pair + " are renders of different scenes: '" + sa + "' (scene file hash " + ha + ") vs '" + sb + "' (" + hb +
           ")");
    const std::string fa = attr(a, cli::kAttrFilm), fb = attr(b, cli::kAttrFilm);
    if (fa != fb) fail(pair + " were rendered differently: '" + fa + "' vs '" + fb + "'");
    const std::string ea = attr(a, cli::kAttrExposure), eb = attr(b, cli::kAttrExposure);
    if (ea != eb) fail(pair + " differ in exposure: " + ea + " vs " + eb);
    if (a.coefficients) {
      const std::string ca = attr(a, kCoeffAttrConvention), cb = attr(b, kCoeffAttrConvention);
      if (ca != cb) fail(pair + " differ in convention: '" + ca + "' vs '" + cb + "'");
    }
  }
  // The same samples twice: same seed and overlapping ranges.
  for (size_t i = 0; i < ins.size(); ++i)
    for (size_t j = i + 1; j < ins.size(); ++j) {
      if (ins[i].seed != ins[j].seed) continue;
      for (const auto& r : ins[i].ranges)
        for (const auto& q : ins[j].ranges)
          if (r.begin < q.end && q.begin < r.end)
            fail(ins[i].path + " and " + ins[j].path + " both hold samples " +
                 std::to_string(std::max(r.begin, q.begin)) + ".." + std::to_string(std::min(r.end, q.end) - 1) +
                 " of seed " + ins[i].seed + ": the same samples twice, not independent ones (render the parts "
                 "with other --spp-range or --seed)");
      if (ins[i].ranges.empty() || ins[j].ranges.empty())
        fail(ins[i].path + " and " + ins[j].path + " have the same seed " + ins[i].seed +
             " and no sample ranges: they may hold the same samples");
    }
}

struct MergeCommand : Command {
  int run(int argc, char** argv) override {
    std::vector<std::string> paths;
    std::string out;
    bool quiet = false;
    cli::CommandArgs args("hydra-fourier merge", kUsage);
    args.text({"-out", "--out", "--out="}, out)
        .flag({"--quiet", "-q"}, quiet)
        .positionals(paths)
        .unknownOption([](const std::string& a) { return "unknown option '" + a + "'"; })
        .missingValue([](const std::string&) { return "-out needs a file name"; });
    if (auto status = args.parse(argc, argv)) return *status;
    if (out.empty()) return args.usageError("-out C.exr is needed");
    if (paths.size() < 2) return args.usageError("at least two images are needed");
    {
      std::string e = out.size() >= 4 ? out.substr(out.size() - 4) : out;
      for (char& c : e) c = char(std::tolower((unsigned char)c));
      if (e != ".exr") return args.usageError("-out must be an .exr file (got '" + out + "')");
    }
    std::vector<Input> ins;
    for (const auto& p : paths) ins.push_back(readInput(p));
    checkCompatible(ins);

    const Input& first = ins[0];
    const bool exact = std::all_of(ins.begin(), ins.end(), [](const Input& i) { return i.hasSums; });
    float exposure = 1.0f;
    const std::string e = attr(first, cli::kAttrExposure);
    if (!e.empty() && !cli::parseHexFloat(e, exposure)) fail(first.path + ": exposure '" + e + "' is not a number");

    // Header: the first input's, with the merged samples.
    Attributes attrs;
    for (const auto& kv : first.attrs) {
      const std::string& k = kv.first;
      if (k.rfind("hydra_fourier:", 0) == 0 || k.rfind("hydraFourier:", 0) == 0) attrs.push_back(kv);
    }
    uint64_t spp = 0;
    std::vector<cli::SampleRange> ranges;
    bool sameSeed = true, rangesKnown = true, partial = false;
    std::string list;
    for (const auto& in : ins) {
      spp += in.spp;
      sameSeed &= in.seed == first.seed;
      rangesKnown &= !in.ranges.empty();
      ranges.insert(ranges.end(), in.ranges.begin(), in.ranges.end());
      partial |= in.partial != "no";
      list += (list.empty() ? "" : ", ") + in.path + " (" + std::to_string(in.spp) + " spp" +
              (in.seed.empty() ? "" : ", seed " + in.seed) + ")";
    }
    cli::setAttribute(attrs, cli::kAttrSpp, std::to_string(spp));
    if (sameSeed && rangesKnown) {
      cli::setAttribute(attrs, cli::kAttrSppRange, formatRanges(ranges));
      cli::setAttribute(attrs, cli::kAttrSppRequested, formatRanges(ranges));
    } else {
      attrs.erase(std::remove_if(attrs.begin(), attrs.end(),
                                 [](const auto& kv) {
                                   return kv.first == cli::kAttrSppRange || kv.first == cli::kAttrSppRequested;
                                 }),
                  attrs.end());
      std::string seeds;
      for (const auto& in : ins) seeds += (seeds.empty() ? "" : ",") + in.seed;
      cli::setAttribute(attrs, cli::kAttrSeed, "mixed: " + seeds);
    }
    cli::setAttribute(attrs, cli::kAttrPartial, partial ? "merged from partial inputs" : "no");
    cli::setAttribute(attrs, "hydra_fourier:merged", std::to_string(ins.size()) + " files: " + list +
                                                         (exact ? "; exact sums" : "; weighted mean of float images"));

    if (first.coefficients) {
      fourier::CoeffFramebuffer merged;
      SampleFilm film;
      if (exact) {
        film = first.sums;
        for (size_t i = 1; i < ins.size(); ++i)
          if (!film.merge(ins[i].sums)) fail(first.path + " and " + ins[i].path + ": their exact-sum layers differ in size");
        merged = normalizedFramebuffer(film, exposure);
      } else {
        merged = weightedMean(ins);
      }
      writeCoefficientExr(out, merged, attrs, exact ? &film : nullptr);
    } else {
      Image img;
      SampleFilm film;
      if (exact) {
        film = first.sums;
        for (size_t i = 1; i < ins.size(); ++i)
          if (!film.merge(ins[i].sums)) fail(first.path + " and " + ins[i].path + ": their exact-sum layers differ in size");
        Image rgb = film.image(exposure);
        rgb.channelNames = {"R", "G", "B"};
        img = cli::shapeChannels(rgb, cli::channelsOf(first.img), false);
        appendSumLayer(img, film, {"R", "G", "B"});
      } else {
        img = first.img;
        const size_t n = img.data.size();
        std::vector<double> acc(n, 0.0);
        for (const auto& in : ins)
          for (size_t i = 0; i < n; ++i) acc[i] += double(in.spp) * in.img.data[i];
        for (size_t i = 0; i < n; ++i) img.data[i] = float(acc[i] / double(spp));
      }
      img.attributes = attrs;
      writeImage(out, img);
    }
    if (!quiet) {
      std::printf("merged %zu %s images (%s) -> %s: %llu spp", ins.size(), first.coefficients ? "coefficient" : "RGB",
                  list.c_str(), out.c_str(), (unsigned long long)spp);
      if (sameSeed && rangesKnown) std::printf(", samples %s of seed %s", formatRanges(ranges).c_str(), first.seed.c_str());
      std::printf(", %s\n", exact ? "exact (sums added: the image of one render of these samples, bit for bit)"
                                  : "weighted mean of the images (not every input has exact sums)");
    }
    if (!exact)
      std::fprintf(stderr,
                   "hydra-fourier merge: note: %s: a weighted mean, equal to one render of these samples up to float "
                   "rounding; parts rendered with --spp-range carry exact sums and merge bit for bit%s\n",
                   out.c_str(),
                   (!first.coefficients && attr(first, cli::kAttrFilm).find("coefficient framebuffer") != std::string::npos)
                       ? " (for the fourier integrator: merge the parts' .coeffs.exr files)"
                       : "");
    if (partial)
      std::fprintf(stderr, "hydra-fourier merge: note: some inputs are partial renders (interrupted or stopped early)\n");
    return 0;
  }

 private:
  static fourier::CoeffFramebuffer weightedMean(const std::vector<Input>& ins) {
    const auto& f = ins[0].coeff;
    fourier::CoeffFramebuffer out(f.width(), f.height(), f.size());
    uint64_t total = 0;
    for (const auto& in : ins) total += in.spp;
    for (int k = 0; k < f.size(); ++k) {
      float* d = out.plane(k);
      for (size_t p = 0; p < f.pixelCount(); ++p) {
        double acc = 0;
        for (const auto& in : ins) acc += double(in.spp) * in.coeff.plane(k)[p];
        d[p] = float(acc / double(total));
      }
    }
    float* w = out.plane(f.size());
    for (size_t p = 0; p < f.pixelCount(); ++p) w[p] = 1.0f;
    return out;
  }
};

}  // namespace
HF_REGISTER_COMMAND(MergeCommand, "merge", "merge renders of one scene (seeds, --spp-range parts) weighted by samples");
}  // namespace hf
