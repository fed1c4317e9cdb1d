// Direct light from area lights against the analytic irradiance, printed rather than asserted
// (the scenes of tests/integrators/test_direct_light_analytic.cpp, which asserts them at fewer
// samples): a 1x1 rect 2 units above a small quad (half size 0.05) moved along x, in every path
// mode; a disk light (R = 1) 1 unit above the origin of a large plane, shaded at (r, 0, 0), down to
// an elevation of 6°. Each line: measured / analytic with its standard error, 1024 spp.
//
//   ./build/bench/measure_direct_light
#include <cstdio>

#include "tests/integrators/direct_light_scenes.h"

using namespace hf::test::direct_light;

int main() {
  try {
    for (double x : {0.0, 20.0, 100.0})
      for (const char* mode : {"mispt", "shadowpt", "naivept"}) {
        Placement pl = overheadRect();
        Measured m = render(pl, {x, 0, 0}, "rgb", mode, 1024, 0.05f);
        const double e = expectedY(pl, {x, 0, 0});
        std::printf("rect x = %5.0f  %-8s  measured %.5f  analytic %.5f  (ratio %.4f ± %.4f)\n", x, mode, m.mean, e,
                    m.mean / e, m.se / e);
      }
    for (double r = 0; r <= 9; r += 1) {
      Placement pl = parallel("disk", 45, 1.0, 1);
      pl.C = {-r, 1, 0};  // the light above the origin, the shaded point at (r, 0, 0)
      for (const char* mode : {"mispt", "shadowpt"}) {
        Measured m = render(pl, {r, 0, 0}, "rgb", mode, 1024);
        const double e = expectedY(pl, {r, 0, 0});
        std::printf("disk r = %.0f (elevation %4.1f deg)  %-8s  measured/analytic %.4f ± %.4f\n", r,
                    std::atan2(1.0, r) * 180 / kPiD, mode, m.mean / e, m.se / e);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "measure_direct_light: %s\n", e.what());
    return 1;
  }
  return 0;
}
