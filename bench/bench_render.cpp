// Render benchmark of the renderer core: the default Cornell box at 256x256, 64 spp, all cores,
// for rgb, spectral and spec32 (and fourier), printing time, Msamples/s and rays/s, and Embree's
// raw single-ray traversal throughput for the same number of incoherent rays as the ceiling.
// Not a test: run it on an idle machine.
//   bench_render [--scene PATH] [--width W] [--height H] [--spp N] [--json out.json] [--integrators a,b,c]
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "hydra_core/geometry/accel.h"
#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/sampling/sampler.h"

using namespace hf;

static double embreeRaysPerSecond(const Scene& scene, uint64_t rayCount, int W, int H) {
  Accel accel(scene);
  PerspectiveCamera cam(scene.camera, W, H);
  // Origins: first hits of camera rays; directions: uniform sphere (incoherent, like bounces).
  std::vector<Vec3> origins;
  for (int i = 0; i < 4096; ++i) {
    Sampler s(1, uint64_t(i), 0);
    Ray r = cam.generate(s.next1D() * W, s.next1D() * H, {0.5f, 0.5f});
    SurfaceHit h;
    if (accel.intersect(r, h)) origins.push_back(h.p + h.ng * 1e-3f);
  }
  if (origins.empty()) return 0;
  const uint64_t chunk = 1 << 14;
  uint64_t chunks = (rayCount + chunk - 1) / chunk;
  auto t0 = std::chrono::steady_clock::now();
  std::atomic<uint64_t> hits{0};
  tbb::parallel_for(uint64_t(0), chunks, [&](uint64_t c) {
    uint64_t local = 0;
    for (uint64_t i = 0; i < chunk; ++i) {
      Sampler s(2, c, i);
      Ray r;
      r.o = origins[(c * chunk + i) % origins.size()];
      r.d = sampleUniformSphere(s.next2D());
      SurfaceHit h;
      local += accel.intersect(r, h);
    }
    hits += local;
  });
  double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return double(chunks * chunk) / sec;
}

int main(int argc, char** argv) {
  std::string scenePath = std::string(HF_SOURCE_DIR) + "/scenes/cornell/cornell.xml";
  int W = 256, H = 256, spp = 64;
  std::string json, list = "rgb,spectral,spec32,fourier";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() { return std::string(i + 1 < argc ? argv[++i] : ""); };
    if (a == "--scene") scenePath = next();
    else if (a == "--width") W = std::stoi(next());
    else if (a == "--height") H = std::stoi(next());
    else if (a == "--spp") spp = std::stoi(next());
    else if (a == "--json") json = next();
    else if (a == "--integrators") list = next();
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<std::string> names;
  std::stringstream ss(list);
  for (std::string s; std::getline(ss, s, ',');) names.push_back(s);

  std::printf("scene %s, %dx%d, %d spp\n", scenePath.c_str(), W, H, spp);
  std::printf("%-10s %9s %12s %12s %12s\n", "integrator", "time s", "Msamples/s", "Mrays/s", "vs Embree");
  std::ostringstream js;
  js << "{\"scene\":\"" << scenePath << "\",\"width\":" << W << ",\"height\":" << H << ",\"spp\":" << spp
     << ",\"results\":[";
  double embree = 0;
  bool first = true;
  for (const std::string& name : names) {
    auto scene = loadHydraScene(scenePath);
    ParamSet ps;
    auto integ = IntegratorRegistry::instance().create("integrator", name, SourceLoc{"bench", 0}, ps);
    RenderOptions opt;
    opt.width = W;
    opt.height = H;
    opt.spp = spp;
    integ->prepare(*scene, opt);
    RenderStats st = integ->render(*scene, opt);
    if (embree == 0) embree = embreeRaysPerSecond(*scene, st.rays, W, H);
    double rps = st.rays / st.seconds;
    std::printf("%-10s %9.3f %12.3f %12.3f %11.1f%%\n", name.c_str(), st.seconds, st.samples / st.seconds * 1e-6,
                rps * 1e-6, 100.0 * rps / embree);
    js << (first ? "" : ",") << "{\"integrator\":\"" << name << "\",\"seconds\":" << st.seconds
       << ",\"samples\":" << st.samples << ",\"rays\":" << st.rays << "}";
    first = false;
  }
  std::printf("%-10s %9s %12s %12.3f %12s\n", "embree", "-", "-", embree * 1e-6, "100%");
  js << "],\"embree_rays_per_second\":" << embree << "}\n";
  if (!json.empty()) std::ofstream(json) << js.str();
  return 0;
}
