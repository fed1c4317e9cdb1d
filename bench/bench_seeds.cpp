// Statistics over many seeds: the bias hunt of the Fourier integrator against the wavelength
// baselines (docs/integrators.md, "Fourier against spec32 on smooth lamps"). Not a test.
//
//   bench_seeds --scene S.xml [--scn-dir D] [--width W --height H] [--spp N] [--seeds K]
//               [--ref-spp R] [--block B] [--out DIR]
//               --config LABEL=INTEGRATOR[,param=value...] [--config ...]
//
// Every configuration is rendered with seeds 1..K (same seeds for every configuration), the
// reference is spec32 at R spp with seed 987654321 (cached in DIR). For each configuration it prints
//   * mean ΔE76 of one render against the reference: mean ± standard deviation over the K seeds;
//   * the relative deviation of the image's mean colour per channel (mean ± standard error);
//   * the B×B-block ΔE of the average of the first two seeds (mean and max over blocks) — what the
//     issue reports;
//   * mean ΔE of the K-seed average against the reference (noise shrinks by √K, bias does not);
//   * the per-pixel noise: mean over pixels of the seed-to-seed standard deviation of L*, a*, b*;
//   * against the FIRST configuration: per block, the difference of the block means in luminance and
//     in each linear-RGB channel, paired over the seeds, divided by its standard error: a z-score.
//     |z| > 4 in many blocks is a bias, not noise. The worst blocks are listed, and the RMS z per
//     channel over all blocks (about 1 without bias).
// Results also go to DIR/seeds.csv.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "bench_common.h"
#include "hydra_core/spectra/color.h"
#include "hydra_core/film/image_metrics.h"
#include "scene_io/image/image_files.h"

using namespace hf;

namespace {

using bench::Config;
using bench::meanColour;

bench::SceneOptions gOpt{"bench_seeds", "", "", "out/bench_seeds", 64, 64, 64, 4096};

Image render(const Config& c, int spp, uint64_t seed, std::string* desc) {
  return bench::render(gOpt, c, spp, seed, nullptr, desc);
}

Config parseConfig(const std::string& s) {
  Config c;
  size_t eq = s.find('=');
  if (eq == std::string::npos) {
    c.label = c.integrator = s;
    return c;
  }
  c.label = s.substr(0, eq);
  std::stringstream ss(s.substr(eq + 1));
  std::string item;
  bool first = true;
  while (std::getline(ss, item, ',')) {
    if (first) {
      c.integrator = item;
      first = false;
      continue;
    }
    size_t e = item.find('=');
    if (e == std::string::npos) {
      std::fprintf(stderr, "bad parameter '%s' in --config %s\n", item.c_str(), s.c_str());
      std::exit(2);
    }
    c.params.emplace_back(item.substr(0, e), item.substr(e + 1));
  }
  return c;
}

// Block means: 4 values per block (R, G, B, Y).
std::vector<double> blockMeans(const Image& img, int B) {
  const int bw = img.width / B, bh = img.height / B;
  std::vector<double> m(size_t(bw) * bh * 4, 0.0);
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      double* o = &m[(size_t(by) * bw + bx) * 4];
      for (int y = by * B; y < (by + 1) * B; ++y)
        for (int x = bx * B; x < (bx + 1) * B; ++x) {
          const float* p = img.at(x, y);
          for (int c = 0; c < 3; ++c) o[c] += p[c];
          o[3] += linearSRGBToXYZ(Vec3(p[0], p[1], p[2])).y;
        }
      for (int c = 0; c < 4; ++c) o[c] /= double(B) * B;
    }
  return m;
}

Image average(const std::vector<Image>& v, size_t count) {
  Image a = v[0];
  for (size_t i = 1; i < count; ++i)
    for (size_t k = 0; k < a.data.size(); ++k) a.data[k] += v[i].data[k];
  for (float& x : a.data) x /= float(count);
  return a;
}

// Mean and max ΔE between the block means of a and b.
std::pair<double, double> blockDeltaE(const Image& a, const Image& b, int B) {
  auto ma = blockMeans(a, B), mb = blockMeans(b, B);
  double s = 0, mx = 0;
  size_t nb = ma.size() / 4;
  for (size_t i = 0; i < nb; ++i) {
    auto clamp01 = [](double v) { return float(std::min(1.0, std::max(0.0, v))); };
    Vec3 ca(clamp01(ma[4 * i]), clamp01(ma[4 * i + 1]), clamp01(ma[4 * i + 2]));
    Vec3 cb(clamp01(mb[4 * i]), clamp01(mb[4 * i + 1]), clamp01(mb[4 * i + 2]));
    double e = deltaE76(xyzToLab(linearSRGBToXYZ(ca)), xyzToLab(linearSRGBToXYZ(cb)));
    s += e;
    mx = std::max(mx, e);
  }
  return {s / double(nb), mx};
}

// Per-pixel noise: the mean over pixels of the seed-to-seed standard deviation of L*, a*, b*
// (linear RGB clamped to [0, 1] as in compareImages).
Vec3 labNoise(const std::vector<Image>& imgs) {
  const int W = imgs[0].width, H = imgs[0].height;
  const double K = double(imgs.size());
  double acc[3] = {0, 0, 0};
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double s[3] = {0, 0, 0}, s2[3] = {0, 0, 0};
      for (const Image& im : imgs) {
        const float* p = im.at(x, y);
        auto c01 = [](float v) { return std::isfinite(v) ? std::min(1.0f, std::max(0.0f, v)) : 0.0f; };
        Vec3 lab = xyzToLab(linearSRGBToXYZ(Vec3(c01(p[0]), c01(p[1]), c01(p[2]))));
        for (int c = 0; c < 3; ++c) s[c] += lab[c], s2[c] += double(lab[c]) * lab[c];
      }
      for (int c = 0; c < 3; ++c) acc[c] += std::sqrt(std::max(0.0, (s2[c] - s[c] * s[c] / K) / (K - 1)));
    }
  const double n = double(W) * H;
  return Vec3(float(acc[0] / n), float(acc[1] / n), float(acc[2] / n));
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 8, B = 8;
  std::vector<Config> cfgs;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() { return std::string(i + 1 < argc ? argv[++i] : ""); };
    if (gOpt.parse(a, next)) continue;
    if (a == "--seeds") seeds = std::stoi(next());
    else if (a == "--block") B = std::stoi(next());
    else if (a == "--config") cfgs.push_back(parseConfig(next()));
    else {
      std::fprintf(stderr, "unknown argument %s (see the header of bench/bench_seeds.cpp)\n", a.c_str());
      return 2;
    }
  }
  const std::string& out = gOpt.out;
  const int W = gOpt.width, H = gOpt.height, spp = gOpt.spp, refSpp = gOpt.refSpp;
  if (gOpt.scene.empty() || cfgs.empty() || seeds < 2) {
    std::fprintf(stderr, "usage: bench_seeds --scene S.xml --config LABEL=INTEGRATOR[,p=v...] ... (--seeds >= 2)\n");
    return 2;
  }
  std::filesystem::create_directories(out);
  std::string stem = std::filesystem::path(gOpt.scene).stem().string();
  std::string refPath = out + "/reference_" + stem + "_spec32_" + std::to_string(W) + "x" + std::to_string(H) + "_" +
                        std::to_string(refSpp) + "spp.exr";
  Image ref;
  if (std::filesystem::exists(refPath)) {
    ref = readImage(refPath);
  } else {
    ref = render({"ref", "spec32", {}}, refSpp, 987654321ull, nullptr);
    writeImage(refPath, ref);
  }
  std::printf("scene %s, %dx%d, %d spp, seeds 1..%d, reference spec32 %d spp (%s), blocks %dx%d\n", gOpt.scene.c_str(), W, H,
              spp, seeds, refSpp, refPath.c_str(), B, B);
  const Vec3 refMean = meanColour(ref);
  std::ofstream csv(out + "/seeds.csv");
  csv << "config,mean_dE,sd_dE,dev_r,dev_g,dev_b,block_dE_2seeds,block_dE_2seeds_max,avg_dE,rms_z_r,rms_z_g,rms_z_b,rms_z_y,"
         "blocks_abs_z_gt4,noise_L,noise_a,noise_b\n";
  std::vector<std::vector<double>> base;
  for (size_t ci = 0; ci < cfgs.size(); ++ci) {
    const Config& c = cfgs[ci];
    std::vector<Image> imgs;
    std::vector<double> de;
    std::vector<Vec3> dev;
    std::string desc;
    for (int s = 1; s <= seeds; ++s) {
      imgs.push_back(render(c, spp, uint64_t(s), s == 1 ? &desc : nullptr));
      de.push_back(compareImages(imgs.back(), ref, CropRect{}).meanDeltaE);
      Vec3 m = meanColour(imgs.back());
      dev.push_back(Vec3(m.x / refMean.x - 1, m.y / refMean.y - 1, m.z / refMean.z - 1));
    }
    double md = 0, sd = 0;
    for (double v : de) md += v / seeds;
    for (double v : de) sd += (v - md) * (v - md) / (seeds - 1);
    sd = std::sqrt(sd);
    double dm[3] = {0, 0, 0}, ds[3] = {0, 0, 0};
    for (const Vec3& v : dev)
      for (int k = 0; k < 3; ++k) dm[k] += v[k] / seeds;
    for (const Vec3& v : dev)
      for (int k = 0; k < 3; ++k) ds[k] += (v[k] - dm[k]) * (v[k] - dm[k]) / (seeds - 1);
    auto [bde, bmax] = blockDeltaE(average(imgs, 2), ref, B);
    Image avg = average(imgs, imgs.size());
    double avgDE = compareImages(avg, ref, CropRect{}).meanDeltaE;
    std::printf("\n%-22s %s\n", c.label.c_str(), desc.c_str());
    std::printf("  mean dE %.4f +- %.4f (sd over seeds)   mean colour dev R %+.3f%% +- %.3f  G %+.3f%% +- %.3f  B %+.3f%% +- %.3f\n",
                md, sd, 100 * dm[0], 100 * std::sqrt(ds[0] / seeds), 100 * dm[1], 100 * std::sqrt(ds[1] / seeds),
                100 * dm[2], 100 * std::sqrt(ds[2] / seeds));
    std::printf("  %dx%d-block dE of a 2-seed average: mean %.3f max %.3f;  %d-seed average: mean dE %.4f\n", B, B, bde,
                bmax, seeds, avgDE);
    Vec3 nz = labNoise(imgs);
    std::printf("  per-pixel noise (sd over seeds): L* %.3f a* %.3f b* %.3f\n", nz.x, nz.y, nz.z);
    std::vector<std::vector<double>> bm;
    for (const Image& im : imgs) bm.push_back(blockMeans(im, B));
    double rz[4] = {0, 0, 0, 0};
    int big = 0;
    if (ci == 0) {
      base = bm;
    } else {
      // Paired over seeds (both configurations rendered with seeds 1..K): d_s = block_s − base_s,
      // z = mean(d) / (sd(d)/√K). Valid whether or not the two share random numbers.
      const size_t nb = bm[0].size() / 4;
      struct Worst {
        double z, mean, baseMean;
        size_t b;
        int ch;
      };
      std::vector<Worst> worst;
      for (size_t b = 0; b < nb; ++b) {
        bool any = false;
        for (int ch = 0; ch < 4; ++ch) {
          size_t i = 4 * b + ch;
          double md2 = 0, vd = 0, m1 = 0, m0 = 0;
          for (int s = 0; s < seeds; ++s) md2 += (bm[s][i] - base[s][i]) / seeds, m1 += bm[s][i] / seeds, m0 += base[s][i] / seeds;
          for (int s = 0; s < seeds; ++s) vd += std::pow(bm[s][i] - base[s][i] - md2, 2) / (seeds - 1);
          double se = std::sqrt(vd / seeds);
          double z = se > 0 ? md2 / se : 0.0;
          rz[ch] += z * z / double(nb);
          if (std::abs(z) > 4) any = true;
          worst.push_back({z, m1, m0, b, ch});
        }
        big += any;
      }
      std::sort(worst.begin(), worst.end(), [](const Worst& a, const Worst& b) { return std::abs(a.z) > std::abs(b.z); });
      const int bw = W / B;
      std::printf("  vs %s, paired over %d seeds: RMS z over %zu blocks R %.2f G %.2f B %.2f Y %.2f (1 = no bias); "
                  "blocks with |z|>4: %d\n",
                  cfgs[0].label.c_str(), seeds, nb, std::sqrt(rz[0]), std::sqrt(rz[1]), std::sqrt(rz[2]), std::sqrt(rz[3]),
                  big);
      const char* chn = "RGBY";
      for (size_t k = 0; k < std::min<size_t>(4, worst.size()); ++k)
        std::printf("    block (%zu,%zu) %c: %.5f vs %.5f (%+.2f%%), z %+.1f\n", (worst[k].b % bw) * B,
                    (worst[k].b / bw) * B, chn[worst[k].ch], worst[k].mean, worst[k].baseMean,
                    worst[k].baseMean != 0 ? 100 * (worst[k].mean / worst[k].baseMean - 1) : 0.0, worst[k].z);
    }
    csv << c.label << "," << md << "," << sd << "," << dm[0] << "," << dm[1] << "," << dm[2] << "," << bde << "," << bmax
        << "," << avgDE << "," << std::sqrt(rz[0]) << "," << std::sqrt(rz[1]) << "," << std::sqrt(rz[2]) << ","
        << std::sqrt(rz[3]) << "," << big << "," << nz.x << "," << nz.y << "," << nz.z << "\n";
    std::fflush(stdout);
  }
  return 0;
}
