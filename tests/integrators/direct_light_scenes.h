// The analytic direct-light scenes of tests/integrators/test_direct_light_analytic.cpp (the test's
// header comment describes them), shared with bench/measure_direct_light.cpp.
#pragma once
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/hydra/vsgf.h"
#include "tests/integrators/render_util.h"

namespace hf::test::direct_light {

using namespace hf;
using namespace hf::test;


constexpr double kRho = 0.5;
constexpr double kPiD = 3.14159265358979323846;

struct V3 {
  double x, y, z;
};
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator*(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dotd(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 crossd(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline V3 normd(V3 a) { return a * (1 / std::sqrt(dotd(a, a))); }

// Irradiance at p (normal n) from a Lambertian polygon of radiance 1 entirely above p's horizon.
inline double polygonIrradiance(const std::vector<V3>& q, V3 p, V3 n) {
  double s = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    V3 a = normd(q[i] - p), b = normd(q[(i + 1) % q.size()] - p);
    double theta = std::acos(std::max(-1.0, std::min(1.0, dotd(a, b))));
    s += theta * dotd(n, normd(crossd(a, b)));
  }
  return 0.5 * std::abs(s);
}

// A light placement: the instance_light matrix (rotation columns X, Y, Z and position C) and the
// light's XML; vertices of its polygon in world space (empty for the point light).
struct Placement {
  std::string name;
  std::string lightXml;
  V3 X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1}, C{0, 0, 0};  // relative to P
  std::vector<V3> localPolygon;                       // in the light's local frame
  bool point = false;
  double intensity = 1;  // point light I (its multiplier)
};

inline std::string lightRect(double hl, double hw, double mult) {
  std::ostringstream s;
  s << "<light id=\"0\" name=\"L\" type=\"area\" shape=\"rect\" distribution=\"diffuse\" visible=\"1\"><size half_length=\""
    << hl << "\" half_width=\"" << hw << "\"/><intensity><color val=\"1 1 1\"/><multiplier val=\"" << mult
    << "\"/></intensity></light>";
  return s.str();
}
inline std::string lightDisk(double r, double mult) {
  std::ostringstream s;
  s << "<light id=\"0\" name=\"L\" type=\"area\" shape=\"disk\" distribution=\"diffuse\" visible=\"1\"><size radius=\""
    << r << "\"/><intensity><color val=\"1 1 1\"/><multiplier val=\"" << mult << "\"/></intensity></light>";
  return s.str();
}
inline std::vector<V3> rectPolygon(double hl, double hw) { return {{-hl, 0, -hw}, {hl, 0, -hw}, {hl, 0, hw}, {-hl, 0, hw}}; }
inline std::vector<V3> diskPolygon(double r) {  // as lights/area.cpp builds it
  std::vector<V3> q;
  for (int i = 0; i < 64; ++i) {
    float a = 2 * kPi * i / 64;
    q.push_back({r * std::cos(a), 0, r * std::sin(a)});
  }
  return q;
}

inline Placement overheadRect() {
  Placement pl;
  pl.name = "overhead rect 1x1 at h=2";
  pl.lightXml = lightRect(0.5, 0.5, 1);
  pl.C = {0, 2, 0};
  pl.localPolygon = rectPolygon(0.5, 0.5);
  return pl;
}
// Facing down at height h, centre at elevation e (degrees) along +x.
inline Placement parallel(const std::string& shape, double elevDeg, double size, double mult) {
  Placement pl;
  const double h = 1, r = h / std::tan(elevDeg * kPiD / 180);
  char b[96];
  std::snprintf(b, sizeof b, "parallel %s %.3g at %g deg", shape.c_str(), size, elevDeg);
  pl.name = b;
  pl.C = {r, h, 0};
  if (shape == "disk") {
    pl.lightXml = lightDisk(size, mult);
    pl.localPolygon = diskPolygon(size);
  } else if (shape == "rect") {
    pl.lightXml = lightRect(size, size, mult);
    pl.localPolygon = rectPolygon(size, size);
  } else {
    pl.point = true;
    pl.intensity = mult;
    pl.lightXml = "<light id=\"0\" name=\"L\" type=\"point\" shape=\"point\" distribution=\"uniform\" visible=\"1\">"
                  "<intensity><color val=\"1 1 1\"/><multiplier val=\"" + std::to_string(mult) + "\"/></intensity></light>";
  }
  return pl;
}
// A 0.2 x 0.2 rect at distance 20 and elevation e, its emitting side (local −Y) towards P (at 1°
// its lower edge is at 0.7°: the whole polygon above the horizon, as Lambert's formula needs).
inline Placement facing(double elevDeg) {
  Placement pl;
  char b[64];
  std::snprintf(b, sizeof b, "facing rect at %g deg", elevDeg);
  pl.name = b;
  double e = elevDeg * kPiD / 180;
  pl.C = {20 * std::cos(e), 20 * std::sin(e), 0};
  pl.Y = normd(pl.C);  // local +Y away from P: emits along −Y, towards P
  pl.Z = {0, 0, 1};
  pl.X = crossd(pl.Y, pl.Z);
  pl.lightXml = lightRect(0.1, 0.1, 50);
  pl.localPolygon = rectPolygon(0.1, 0.1);
  return pl;
}

inline std::string matrixString(V3 X, V3 Y, V3 Z, V3 C) {
  std::ostringstream s;
  s.precision(17);
  s << X.x << " " << Y.x << " " << Z.x << " " << C.x << " " << X.y << " " << Y.y << " " << Z.y << " " << C.y << " "
    << X.z << " " << Y.z << " " << Z.z << " " << C.z << " 0 0 0 1";
  return s.str();
}

// Expected pixel luminance for a placement around P.
inline double expectedY(const Placement& pl, V3 P) {
  V3 n{0, 1, 0};
  double mult = 1;
  if (pl.point) {
    V3 d = pl.C;
    double d2 = dotd(d, d);
    return kRho / kPiD * pl.intensity * (d.y / std::sqrt(d2)) / d2;
  }
  // multiplier from the XML
  size_t m = pl.lightXml.find("multiplier val=\"");
  mult = std::stod(pl.lightXml.substr(m + 16));
  std::vector<V3> q;
  for (const V3& l : pl.localPolygon) q.push_back(P + pl.C + pl.X * l.x + pl.Y * l.y + pl.Z * l.z);
  return kRho / kPiD * mult * polygonIrradiance(q, P, n);
}

inline std::string sceneXml(const Placement& pl, V3 P, int spp) {
  std::ostringstream s;
  s.precision(17);
  s << R"(<materials_lib><material id="0" name="white" type="diffuse"><bsdf type="lambert"/><reflectance val="0.5"/></material></materials_lib>
<geometry_lib><mesh id="0" name="plane" type="vsgf" loc="plane.vsgf"/></geometry_lib>
<lights_lib>)" << pl.lightXml << R"(</lights_lib>
<cam_lib><camera id="0" name="c" type="uvn"><fov>10</fov><nearClipPlane>0.01</nearClipPlane><farClipPlane>1000</farClipPlane>)"
    << "<position>" << P.x << " " << P.y + 0.1 << " " << P.z << "</position><look_at>" << P.x << " " << P.y << " "
    << P.z << "</look_at><up>0 0 1</up></camera></cam_lib>"
    << R"(<render_lib><render_settings type="HydraModern" id="0"><width>8</width><height>8</height><trace_depth>1</trace_depth><diff_trace_depth>1</diff_trace_depth><maxRaysPerPixel>)"
    << spp << R"(</maxRaysPerPixel></render_settings></render_lib>
<scenes><scene id="0"><instance id="0" mesh_id="0" matrix=")"
    << matrixString({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, P) << R"("/>
<instance_light id="0" light_id="0" matrix=")"
    << matrixString(pl.X, pl.Y, pl.Z, P + pl.C) << R"("/></scene></scenes>)";
  return s.str();
}

// A square plane of half size s (80: a 1° ray runs 57 units over it), normal +Y.
inline std::string planeVsgf(float s) {
  Mesh m;
  m.positions = {{-s, 0, -s}, {s, 0, -s}, {s, 0, s}, {-s, 0, s}};
  m.normals.assign(4, Vec3(0, 1, 0));
  m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 2, 1, 0, 3, 2};
  m.materialIds = {0, 0};
  return writeVsgf(m);
}

struct Measured {
  double mean = 0, se = 0;
};

inline Measured render(const Placement& pl, V3 P, const std::string& integ, const std::string& mode, int spp,
                float planeHalfSize = 80, uint64_t seed = 3) {
  std::map<std::string, std::string> files = {{"vfs/scene.xml", sceneXml(pl, P, spp)},
                                              {"vfs/plane.vsgf", planeVsgf(planeHalfSize)}};
  LoadOptions lo;
  lo.readFile = [&files](const std::string& p) -> std::optional<std::string> {
    auto it = files.find(p);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
  auto scene = loadHydraScene("vfs/scene.xml", lo);
  ParamSet ps;
  ps.set("mode", mode, SourceLoc{"test", 0});
  auto in = IntegratorRegistry::instance().create("integrator", integ, SourceLoc{"test", 0}, ps);
  RenderOptions opt;
  opt.width = opt.height = 8;
  opt.spp = spp;
  opt.seed = seed;
  in->prepare(*scene, opt);
  in->render(*scene, opt);
  Image img = in->film().image();
  std::vector<double> y;
  for (int py = 0; py < img.height; ++py)
    for (int px = 0; px < img.width; ++px) {
      const float* c = img.at(px, py);
      y.push_back(luminance(Vec3(c[0], c[1], c[2])));
    }
  Measured m;
  for (double v : y) m.mean += v;
  m.mean /= y.size();
  double var = 0;
  for (double v : y) var += (v - m.mean) * (v - m.mean);
  m.se = std::sqrt(var / (y.size() - 1) / y.size());
  return m;
}

}  // namespace hf::test::direct_light
