// The final conversion of the coefficient film (integrators/fourier_common.cpp): the parallel,
// blocked normalisation gives, for every pixel and channel, exactly SampleFilm::mean × exposure
// rounded to float (weights 1), whatever the image size (sizes that leave partial blocks), and
// framebufferToRGB's parallel rows equal a one-pixel-at-a-time conversion bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "hydra_core/spectra/color.h"
#include "hydra_core/film/film.h"
#include "integrators/fourier_common.h"

using namespace hf;

namespace {
SampleFilm randomFilm(int w, int h, int n, uint32_t seed) {
  SampleFilm f(w, h, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-3.0f, 5.0f);
  std::vector<float> v(static_cast<size_t>(n));
  for (size_t p = 0; p < f.pixelCount(); ++p) {
    const int samples = int(rng() % 4);  // 0 samples: a black pixel
    for (int s = 0; s < samples; ++s) {
      for (auto& x : v) x = u(rng) * std::ldexp(1.0f, int(rng() % 20) - 10);
      f.add(p, v.data());
    }
  }
  return f;
}
}  // namespace

TEST(FilmConversion, NormalisedFramebufferIsTheMeanTimesExposureForEverySize) {
  for (int w : {1, 7, 64, 131})
    for (int n : {1, 5, 21, 64}) {
      const int h = w == 131 ? 37 : 3;
      const SampleFilm f = randomFilm(w, h, n, uint32_t(w * 100 + n));
      const float exposure = 0.75f;
      const fourier::CoeffFramebuffer fb = normalizedFramebuffer(f, exposure);
      ASSERT_EQ(fb.width(), w);
      ASSERT_EQ(fb.height(), h);
      ASSERT_EQ(fb.size(), n);
      for (size_t p = 0; p < f.pixelCount(); ++p) {
        for (int k = 0; k < n; ++k) {
          const float want = float(f.mean(p, k) * double(exposure));
          ASSERT_EQ(std::memcmp(&fb.plane(k)[p], &want, 4), 0) << w << "x" << h << " n " << n << " p " << p << " k " << k;
        }
        ASSERT_EQ(fb.plane(n)[p], 1.0f);
      }
    }
}

TEST(FilmConversion, ParallelRgbEqualsPixelByPixel) {
  const SampleFilm f = randomFilm(131, 37, 21, 9);
  const fourier::CoeffFramebuffer fb = normalizedFramebuffer(f, 1.0f);
  ParamSet none;
  FourierSetup setup(none);
  for (fourier::ColorMethod m : {fourier::ColorMethod::Zeroth, fourier::ColorMethod::Mese}) {
    fourier::MeseCounts counts;
    const Image img = setup.framebufferToRGB(fb, m, 2.0f, &counts);
    std::unique_ptr<fourier::LinearColor> linear;
    if (fourier::isLinearMethod(m))
      linear = std::make_unique<fourier::LinearColor>(fourier::linearColor(cieMatcher(), m, fb.size(), nullptr));
    fourier::MeseCounts one;
    std::vector<float> xyz(3 * fb.pixelCount());
    for (int y = 0; y < fb.height(); ++y)  // one row at a time
      fb.toXYZRows(cieMatcher(), m, nullptr, y, y + 1, xyz.data(), &one, linear.get());
    for (size_t p = 0; p < fb.pixelCount(); ++p) {
      Vec3 rgb = xyzToLinearSRGB(Vec3(xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2])) * 2.0f;
      for (int c = 0; c < 3; ++c) {
        const float want = std::isfinite(rgb[c]) ? rgb[c] : 0.0f;
        ASSERT_EQ(std::memcmp(&img.data[3 * p + c], &want, 4), 0) << "pixel " << p << " c " << c;
      }
    }
    EXPECT_EQ(counts.total(), one.total());
    if (m == fourier::ColorMethod::Mese) EXPECT_GT(counts.total(), 0u);
  }
}
