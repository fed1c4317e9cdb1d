// Direct light from area lights against analytic irradiance, at grazing elevations and far from
// the world origin, in every integrator and every path mode.
//
// The scene: a large diffuse plane (reflectance 0.5, flat spectrum) through the point P, a light
// above it, and a camera looking straight down at P through a narrow field of view (the 8x8 image
// covers ±0.009 units around P, where the irradiance is constant to 1e-4). Direct light only
// (trace_depth 1), so every pixel's luminance is (ρ/π)·E(P), with E from Lambert's polygon formula
// for the exact polygon the renderer builds (rect: 4 vertices; disk: the 64-gon) and I·cosθ/d² for
// the point light (the control: a delta light has no surface to hit). The whole scene is translated
// by 0, 10 and 1000 units along every axis.
//
// Placements: "overhead" = a 1x1 rect 2 units above P; "parallel" = a disk (R = 0.25) or rect
// (0.5 x 0.5) facing down at height 1, at the horizontal distance that puts its centre at elevation
// e (down to 1°: d = 57) — grazing both at P and at the light; "facing" = a rect at distance 20
// and elevation e, turned to face P — grazing at P only.
//
// Tolerance: 4 standard errors (estimated from the 64 pixel means) + 0.5 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/hydra/vsgf.h"
#include "tests/integrators/direct_light_scenes.h"
#include "tests/integrators/render_util.h"

using namespace hf;
using namespace hf::test;

using namespace hf::test::direct_light;

namespace {
const std::vector<std::string> kIntegrators = {"rgb", "spectral", "spec32", "fourier"};
const std::vector<double> kTranslations = {0, 10, 1000};

void check(const Placement& pl, const std::string& mode, int spp) {
  for (double t : kTranslations) {
    const V3 P{t, t, t};
    const double expected = expectedY(pl, P);
    for (const auto& integ : kIntegrators) {
      Measured m = render(pl, P, integ, mode, spp);
      const double tol = 4 * m.se + 0.005 * expected;
      EXPECT_NEAR(m.mean, expected, tol) << pl.name << ", scene translated by " << t << ", " << integ << " " << mode
                                         << ": measured/analytic = " << m.mean / expected << " (standard error "
                                         << m.se / expected << ")";
    }
  }
}

}  // namespace

// The helper itself: Lambert's formula for the 64-gon against the closed form for a parallel disk
// (E = π/2 · (1 − (h²+r²−R²)/√((h²+r²+R²)² − 4r²R²))), which differ by the polygon's missing area.
TEST(DirectLightAnalytic, PolygonFormulaMatchesTheDiskClosedForm) {
  for (double r : {0.0, 1.0, 5.0, 20.0}) {
    const double h = 1, R = 0.25;
    std::vector<V3> q;
    for (const V3& l : diskPolygon(R)) q.push_back({l.x + r, h, l.z});
    double E = polygonIrradiance(q, {0, 0, 0}, {0, 1, 0});
    double a = h * h + r * r;
    double closed = kPiD / 2 * (1 - (a - R * R) / std::sqrt((a + R * R) * (a + R * R) - 4 * r * r * R * R));
    EXPECT_NEAR(E / closed, 1.0, 0.003) << "r = " << r;  // the 64-gon has 0.16 % less area
    EXPECT_LT(E, closed);
  }
  // and a point far away: E -> A cos² / d² (cosθ at both ends)
  std::vector<V3> q;
  for (const V3& l : rectPolygon(0.01, 0.01)) q.push_back({l.x + 3, 4, l.z});
  EXPECT_NEAR(polygonIrradiance(q, {0, 0, 0}, {0, 1, 0}) / (4e-4 * 0.8 * 0.8 / 25), 1.0, 1e-3);
}

// The case: a 1x1 rect light 2 units above the receiver, the whole scene moved away from
// the origin (before the fix: 0.00038 instead of 0.071 at 20 units with mispt/shadowpt).
TEST(DirectLightAnalytic, OverheadRectAwayFromTheOrigin) {
  for (const char* mode : {"mispt", "shadowpt", "naivept"}) check(overheadRect(), mode, 64);
}

// Lights parallel to the receiver, their centre at elevations from 45° down to 1° (before the fix
// light was lost below about 11°, independent of the light's size).
TEST(DirectLightAnalytic, ParallelDiskAtGrazingElevations) {
  for (double e : {45.0, 20.0, 10.0, 5.0, 2.0, 1.0})
    for (const char* mode : {"mispt", "shadowpt"}) check(parallel("disk", e, 0.25, 10), mode, 32);
}
TEST(DirectLightAnalytic, ParallelRectAtGrazingElevations) {
  for (double e : {10.0, 2.0, 1.0})
    for (const char* mode : {"mispt", "shadowpt"}) check(parallel("rect", e, 0.25, 10), mode, 32);
}
TEST(DirectLightAnalytic, FacingRectAtGrazingElevations) {
  for (double e : {10.0, 1.0})
    for (const char* mode : {"mispt", "shadowpt"}) check(facing(e), mode, 32);
}
// The control: a point light in the same places has no surface to hit and was always right.
TEST(DirectLightAnalytic, PointLightAtGrazingElevations) {
  for (double e : {45.0, 5.0, 1.0}) check(parallel("point", e, 0, 10), "shadowpt", 4);
}
// BSDF sampling alone finds a small light near the horizon too rarely for a test (cosine-weighted
// probability ~1e-6 at 1°): naivept is checked with a large disk (R = 1) at 45° and 20°.
TEST(DirectLightAnalytic, NaiveLargeDisk) {
  check(parallel("disk", 45, 1.0, 1), "naivept", 256);
  check(parallel("disk", 20, 1.0, 1), "naivept", 2048);
}
