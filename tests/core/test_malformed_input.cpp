// Broken, hostile or absurd input, run as a user would run it (the hydra-fourier executable): for
// every reader, truncated files, counts that disagree with the file size, indices out of range,
// NaN/Inf, absurd sizes, names that are not UTF-8, a folder where a file is expected, a file that
// changes between `validate` and the render. Each case must exit with status 1, print exactly one
// line "hydra-fourier: <location>: <what>" naming where the problem is, write no output file (and
// leave no temporary one). Under the sanitizer build (scripts/test_sanitizers.sh) the same cases
// also prove that no reader crashes, overflows or reads out of bounds on them.
#include <gtest/gtest.h>
#include <OpenImageIO/imageio.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"
#include "scene_io/hydra/vsgf.h"

namespace fs = std::filesystem;

namespace {

const std::string kExe = HF_BINARY_DIR "/tools/hydra-fourier";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), std::streamsize(bytes.size()));
}
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
// A string literal with its embedded NULs (the whole array but the terminator).
template <size_t N>
std::string bytesOf(const char (&a)[N]) {
  return std::string(a, N - 1);
}
void replaceOnce(std::string& s, const std::string& from, const std::string& to) {
  size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << "'" << from << "' not in the text";
  s.replace(at, from.size(), to);
}
// 1-based line of the first occurrence of `what` in `text`.
int lineOf(const std::string& text, const std::string& what) {
  size_t at = text.find(what);
  if (at == std::string::npos) return -1;
  return 1 + int(std::count(text.begin(), text.begin() + long(at), '\n'));
}

// A small valid scene: a textured quad lit by a point light, one spectrum file, one texture.
const char* kSceneXml = R"(<?xml version="1.0"?>
<textures_lib>
  <texture id="0" name="tex" loc="tex.image4ub" />
</textures_lib>
<spectra_lib>
  <spectrum id="0" name="white" loc="spd/white.spd" />
</spectra_lib>
<materials_lib>
  <material id="0" name="wall" type="diffuse">
    <reflectance val="0.5 0.5 0.5">
      <texture id="0" type="texref" />
    </reflectance>
  </material>
  <material id="1" name="grey" type="diffuse">
    <reflectance val="1">
      <spectrum id="0" type="ref" />
    </reflectance>
  </material>
</materials_lib>
<geometry_lib>
  <mesh id="0" name="quad" type="vsgf" loc="quad.vsgf" />
</geometry_lib>
<lights_lib>
  <light id="0" name="lamp" type="point" shape="point" distribution="omni" visible="1">
    <intensity>
      <color val="1 1 1" />
      <multiplier val="4" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>45</fov>
    <nearClipPlane>0.01</nearClipPlane>
    <farClipPlane>100.0</farClipPlane>
    <position>0 0 3</position>
    <look_at>0 0 0</look_at>
    <up>0 1 0</up>
  </camera>
</cam_lib>
<render_lib>
  <render_settings type="HydraModern" id="0">
    <width>8</width>
    <height>6</height>
    <trace_depth>3</trace_depth>
    <diff_trace_depth>3</diff_trace_depth>
    <maxRaysPerPixel>1</maxRaysPerPixel>
    <integrator type="spectral" />
  </render_settings>
</render_lib>
<scenes>
  <scene id="0" name="scene">
    <instance id="0" mesh_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 2 0 0 0 1" />
  </scene>
</scenes>
)";

const char* kIesLight = R"(<light id="0" name="lamp" type="point" shape="point" distribution="ies" visible="1">
    <intensity>
      <color val="1 1 1" />
      <multiplier val="4" />
    </intensity>
    <ies loc="lamp.ies" />
  </light>)";
const char* kOmniLight = R"(<light id="0" name="lamp" type="point" shape="point" distribution="omni" visible="1">
    <intensity>
      <color val="1 1 1" />
      <multiplier val="4" />
    </intensity>
  </light>)";
const char* kGoodIes = "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 50 0\n";

hf::Mesh quadMesh() {
  hf::Mesh m;
  m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 1, 2, 0, 2, 3};
  m.materialIds = {0, 1};
  return m;
}
// .vsgf layout (scene_io/hydra/vsgf.h): 24-byte header, then float4 positions.
constexpr size_t kVsgfPositions = 24;
size_t vsgfIndicesOffset(const hf::Mesh& m) { return 24 + m.positions.size() * (16 + 16 + 8); }

std::string image4ub(int32_t w, int32_t h, size_t texels) {
  std::string b(8 + 4 * texels, '\x80');
  std::memcpy(&b[0], &w, 4);
  std::memcpy(&b[4], &h, 4);
  return b;
}

// Writes a float EXR with OpenImageIO directly (hf::writeImage would replace NaN by 0).
void writeRawExr(const fs::path& p, int w, int h, const std::vector<std::string>& names, const std::vector<float>& px) {
  OIIO::ImageSpec spec(w, h, int(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  auto out = OIIO::ImageOutput::create("openexr");
  ASSERT_TRUE(out && out->open(p.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  out->close();
}
// Patches the dataWindow of an EXR header to (0,0)-(x1,y1): an absurd size in a tiny file.
void patchExrDataWindow(const fs::path& p, int32_t x1, int32_t y1) {
  std::string b = slurp(p);
  const std::string key("dataWindow\0box2i\0", 17);
  size_t at = b.find(key);
  ASSERT_NE(at, std::string::npos);
  at += key.size() + 4;  // attribute size (16)
  int32_t box[4] = {0, 0, x1, y1};
  std::memcpy(&b[at], box, 16);
  spit(p, b);
}

struct Result {
  int status = -1;
  std::string out, err;
};

// The working folder with the valid base scene, and the checks. Public: the cases below reach in.
class MalformedInput : public ::testing::Test {
 public:
  void SetUp() override {
    if (!fs::exists(kExe)) GTEST_SKIP() << "hydra-fourier is not built (" << kExe << ")";
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');  // "Case/Name" of a parameterised test
    dir_ = fs::temp_directory_path() / ("hf_malformed_" + std::to_string(getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "spd");
    xml_ = kSceneXml;
    spit(dir_ / "spd" / "white.spd", "360 0.5\n830 0.5\n");
    spit(dir_ / "tex.image4ub", image4ub(2, 2, 4));
    spit(dir_ / "quad.vsgf", hf::writeVsgf(quadMesh()));
    spit(dir_ / "lamp.ies", kGoodIes);
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  void writeScene() { spit(dir_ / "scene.xml", xml_); }
  Result run(const std::string& args) {
    Result r;
    std::string cmd = "cd " + quote(dir_.string()) + " && " + quote(kExe) + " " + args + " >" +
                      quote((dir_ / "stdout.txt").string()) + " 2>" + quote((dir_ / "stderr.txt").string());
    int s = std::system(cmd.c_str());
    r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    r.out = slurp(dir_ / "stdout.txt");
    r.err = slurp(dir_ / "stderr.txt");
    fs::remove(dir_ / "stdout.txt");
    fs::remove(dir_ / "stderr.txt");
    return r;
  }
  // Renders scene.xml (written from xml_) to out.png and checks the failure: status 1, one line
  // "hydra-fourier: " + where + ...what..., no out.png, no temporary file.
  void expectRejected(const std::string& where, const std::string& what, const std::string& scene = "scene.xml") {
    if (scene == "scene.xml") writeScene();
    expectFails("-in " + quote(scene) + " -out out.png --quiet", where, what, "out.png");
  }
  void expectFails(const std::string& args, const std::string& where, const std::string& what, const std::string& output) {
    Result r = run(args);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "exactly one line expected:\n" << r.err;
    // "hydra-fourier: WHERE..." or, from a sub-command, "hydra-fourier COMMAND: WHERE..."
    std::string err = r.err;
    const size_t colon = err.find(": ");
    if (err.rfind("hydra-fourier ", 0) == 0 && colon != std::string::npos && err.find(' ', 14) > colon - 1 &&
        err.find(' ', 14) >= colon)
      err = "hydra-fourier" + err.substr(colon);
    const std::string prefix = "hydra-fourier: " + where;
    EXPECT_EQ(err.compare(0, prefix.size(), prefix), 0) << "expected '" << prefix << "...':\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << "expected '" << what << "' in:\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / output)) << output << " was written";
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "left behind: " << e.path();
  }
  std::string at(const std::string& text) { return "scene.xml:" + std::to_string(lineOf(xml_, text)) + ": "; }
  fs::path dir_;
  std::string xml_;
};

// ---- the cases, one table per reader
//
// Each case introduces one defect into the valid base scene (or writes the one input it needs) and
// runs hydra-fourier on it: by default `-in scene.xml -out out.png --quiet` (scene.xml written from
// xml_), else the case's own arguments. Every case is its own named test,
// <Reader>/MalformedInputCase.FailsWithOneLocatedMessage/<Case>, and checks the same thing
// (expectFails): exit status 1, exactly one line "hydra-fourier: <where>...", <what> in it, no
// out.png and no temporary file left behind.

using Make = std::function<void(MalformedInput&)>;

// Where the message must point: a literal beginning ("spd/white.spd:2: "), or the scene.xml line
// holding a text, taken from the scene as the defect left it.
struct Where {
  Where(const char* s) : text(s) {}
  Where(std::string s) : text(std::move(s)) {}
  static Where sceneLineOf(std::string marker) {
    Where w(std::move(marker));
    w.sceneLine = true;
    return w;
  }
  std::string text;
  bool sceneLine = false;
};
Where line(const std::string& marker) { return Where::sceneLineOf(marker); }

struct Defect {
  std::string name;  // the test's name
  Make make;         // introduces the defect
  Where where;
  std::string what;
  std::string args = "";  // empty: render scene.xml to out.png
};
std::ostream& operator<<(std::ostream& o, const Defect& d) { return o << d.name; }

// Building blocks for `make`.
Make replaceXml(std::string from, std::string to) {
  return [=](MalformedInput& t) { replaceOnce(t.xml_, from, to); };
}
Make writeFile(std::string rel, std::string bytes) {
  return [=](MalformedInput& t) { spit(t.dir_ / rel, bytes); };
}
Make folderAt(std::string rel) {  // a folder where a file is expected
  return [=](MalformedInput& t) {
    fs::remove(t.dir_ / rel);
    fs::create_directories(t.dir_ / rel);
  };
}
Make patchFile(std::string rel, std::function<void(std::string&)> patch) {
  return [=](MalformedInput& t) {
    std::string b = slurp(t.dir_ / rel);
    patch(b);
    spit(t.dir_ / rel, b);
  };
}
Make both(Make a, Make b) {
  return [=](MalformedInput& t) {
    a(t);
    if (!::testing::Test::HasFatalFailure()) b(t);
  };
}
template <class T>
std::function<void(std::string&)> store(size_t offset, T value) {  // overwrite bytes at an offset
  return [=](std::string& b) { std::memcpy(&b[offset], &value, sizeof value); };
}
std::function<void(std::string&)> truncateTo(size_t num, size_t den) {  // keep the first num/den
  return [=](std::string& b) { b = b.substr(0, b.size() * num / den); };
}

const std::vector<Defect> kSceneXmlCases = {
    {"XmlTruncated", [](MalformedInput& t) { t.xml_ = t.xml_.substr(0, t.xml_.find("<cam_lib>") + 30); }, "scene.xml:",
     "malformed XML"},
    {"XmlBinaryGarbage", [](MalformedInput& t) { t.xml_ = bytesOf("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xfe<<<"); },
     "scene.xml", ""},
    {"XmlEmptyFile", [](MalformedInput& t) { t.xml_.clear(); }, "scene.xml", "no <scenes><scene>"},
    {"SceneIsAFolder", folderAt("folder.xml"), "'folder.xml' is a folder", "", "-in folder.xml -out out.png --quiet"},
    {"SceneFileNameIsNotUtf8", writeFile("sc\xe8ne\xff.xml", "<scenes>"), "sc\\xe8ne\\xff.xml:", "malformed XML",
     "-in " + quote("sc\xe8ne\xff.xml") + " -out out.png --quiet"},  // Latin-1 bytes
    {"InstanceMeshIdOutOfRange", replaceXml("mesh_id=\"0\"", "mesh_id=\"7\""), line("mesh_id=\"7\""),
     "mesh_id 7 is not in geometry_lib"},
    {"InstanceLightIdDangling", replaceXml("light_id=\"0\"", "light_id=\"3\""), line("light_id=\"3\""),
     "light_id 3 is not in lights_lib"},
    {"TextureIdDangling", replaceXml("<texture id=\"0\" type=\"texref\" />", "<texture id=\"9\" type=\"texref\" />"),
     line("<texture id=\"9\""), "texture id 9 is not in textures_lib"},
    {"SpectrumIdDangling", replaceXml("<spectrum id=\"0\" type=\"ref\" />", "<spectrum id=\"5\" type=\"ref\" />"),
     line("<spectrum id=\"5\""), "spectrum id 5 is not in spectra_lib"},
    {"DuplicateMeshId",
     replaceXml("</geometry_lib>", "  <mesh id=\"0\" name=\"again\" type=\"vsgf\" loc=\"quad.vsgf\" />\n</geometry_lib>"),
     line("name=\"again\""), "duplicate mesh id 0"},
    {"NanInInstanceMatrix", replaceXml("mesh_id=\"0\" matrix=\"1 0", "mesh_id=\"0\" matrix=\"nan 0"),
     line("matrix=\"nan"), "non-finite number 'nan'"},
    {"InfInCameraPosition", replaceXml("<position>0 0 3</position>", "<position>0 inf 3</position>"),
     line("<position>"), "non-finite number 'inf'"},
    {"MatrixWithFifteenNumbers",
     replaceXml("matrix=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\" />\n    <instance_light",
                "matrix=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\" />\n    <instance_light"),
     line("0 0 0 0\" />"), "must have 16 numbers, got 15"},
    {"MatrixScaleOverflowsToInfinity", replaceXml("mesh_id=\"0\" matrix=\"1 0 0 0", "mesh_id=\"0\" matrix=\"3e38 0 0 3e38"),
     line("matrix=\"3e38"), "non-finite"},
    {"CameraUpParallelToTheView", replaceXml("<up>0 1 0</up>", "<up>0 0 -2</up>"), line("<up>"),
     "camera up vector is zero or parallel to the viewing direction"},
    {"IdOutOfTheIntegerRange", replaceXml("mesh_id=\"0\"", "mesh_id=\"4294967296\""), line("mesh_id=\"4294967296\""),
     "out of range"},
    {"AbsurdImageSize", replaceXml("<width>8</width>", "<width>2000000000</width>"), line("<render_settings"), "width"},
    {"NegativeTraceDepth", replaceXml("<trace_depth>3</trace_depth>", "<trace_depth>-2</trace_depth>"),
     line("<render_settings"), "trace depths must not be negative"},
    {"HugeSampleCount",
     replaceXml("<maxRaysPerPixel>1</maxRaysPerPixel>", "<maxRaysPerPixel>99999999999999</maxRaysPerPixel>"),
     line("<maxRaysPerPixel>"), "integer '99999999999999' in <maxRaysPerPixel> is out of range"},
    {"UnknownMaterialType", replaceXml("name=\"grey\" type=\"diffuse\"", "name=\"grey\" type=\"difuse\""),
     line("type=\"difuse\""), "unsupported material type 'difuse'"},
    {"MeshFileIsAFolder", both(folderAt("meshdir.vsgf"), replaceXml("loc=\"quad.vsgf\"", "loc=\"meshdir.vsgf\"")),
     line("loc=\"meshdir.vsgf\""), "meshdir.vsgf"},
    {"MeshFileNameIsNotUtf8", replaceXml("loc=\"quad.vsgf\"", "loc=\"qu\xe4\xff.vsgf\""), line("loc=\"qu"),
     "qu\\xe4\\xff.vsgf' not found"},
    {"MeshFileIsADevice", replaceXml("loc=\"quad.vsgf\"", "loc=\"/dev/zero\""), line("loc=\"/dev/zero\""), "/dev/zero"},
};

// .vsgf layout (scene_io/hydra/vsgf.h): 24-byte header (vertex count at 8, index count at 12), then
// float4 positions.
const float kNan = std::numeric_limits<float>::quiet_NaN();
const float kMinusInf = -std::numeric_limits<float>::infinity();
const std::vector<Defect> kVsgfCases = {
    {"VsgfTruncated", patchFile("quad.vsgf", truncateTo(1, 2)), line("loc=\"quad.vsgf\""), "truncated .vsgf"},
    {"VsgfEmptyFile", writeFile("quad.vsgf", ""), line("loc=\"quad.vsgf\""), "truncated .vsgf (header"},
    {"VsgfVertexCountDisagreesWithFileSize", patchFile("quad.vsgf", store<uint32_t>(8, 5000)), line("loc=\"quad.vsgf\""),
     "header says 5000 vertices"},
    {"VsgfAbsurdCounts",
     both(patchFile("quad.vsgf", store<uint32_t>(8, 0xffffffffu)), patchFile("quad.vsgf", store<uint32_t>(12, 0xffffffffu))),
     line("loc=\"quad.vsgf\""), "truncated .vsgf"},
    {"VsgfIndexOutOfRange", patchFile("quad.vsgf", store<uint32_t>(vsgfIndicesOffset(quadMesh()) + 4 * 4, 4)),
     line("loc=\"quad.vsgf\""), "index 4 = 4 is out of range (4 vertices)"},
    {"VsgfIndexCountNotMultipleOfThree", patchFile("quad.vsgf", store<uint32_t>(12, 5)), line("loc=\"quad.vsgf\""),
     "index count 5 is not a multiple of 3"},
    {"VsgfNanPosition", patchFile("quad.vsgf", store(kVsgfPositions + 16 * 2 + 4, kNan)), line("loc=\"quad.vsgf\""),
     "vertex 2 has a non-finite position"},
    {"VsgfInfPosition", patchFile("quad.vsgf", store(kVsgfPositions, kMinusInf)), line("loc=\"quad.vsgf\""),
     "vertex 0 has a non-finite position"},
};

Make spd(std::string text) { return writeFile("spd/white.spd", std::move(text)); }
const std::vector<Defect> kSpdCases = {
    {"SpdNanValue", spd("360 0.5\n500 nan\n830 0.5\n"), "spd/white.spd:2: ", "'nan' is not"},
    {"SpdInfWavelength", spd("360 0.5\ninf 0.5\n"), "spd/white.spd:2: ", "wavelength 'inf'"},
    {"SpdOverflowingNumber", spd("360 0.5\n830 1e39\n"), "spd/white.spd:2: ", "1e39"},
    {"SpdDuplicateWavelength", spd("360 0.5\n500 0.5\n500 0.6\n830 0.5\n"), "spd/white.spd:3: ", "duplicate wavelength"},
    {"SpdDescendingWavelengths", spd("360 0.5\n830 0.5\n400 0.5\n"), "spd/white.spd:3: ", "ascending"},
    {"SpdEmptyFile", spd(""), "spd/white.spd:1: ", "no samples"},
    {"SpdThreeFields", spd("360 0.5\n400 0.5 0.7\n"), "spd/white.spd:2: ", "found 3 fields"},
    {"SpdBinaryGarbage", spd(bytesOf("\x00\x01\xff\xfe garbage\n\x7f\x80 \x81\n")), "spd/white.spd:1: ", "not a number"},
    {"SpdIsAFolder", folderAt("spd/white.spd"), line("loc=\"spd/white.spd\""), "spd/white.spd"},
};

// The material's spectrum from spd/refl.csv (loc, with an optional ":column"), which holds `text`.
Make csv(std::string text, std::string loc) {
  return both(writeFile("spd/refl.csv", std::move(text)), replaceXml("loc=\"spd/white.spd\"", "loc=\"" + loc + "\""));
}
const std::vector<Defect> kCsvCases = {
    {"CsvRowWithWrongColumnCount", csv("nm,a,b\n360,0.1,0.2\n500,0.3\n830,0.4,0.5\n", "spd/refl.csv:b"),
     "spd/refl.csv:3: ", "row has 2 columns, the header has 3"},
    {"CsvUnterminatedQuote", csv("nm,\"a\n360,0.1\n", "spd/refl.csv"), "spd/refl.csv:1: ", "unterminated quote"},
    {"CsvMissingColumn", csv("nm,a,b\n360,0.1,0.2\n830,0.4,0.5\n", "spd/refl.csv:nosuch"), "spd/refl.csv:1: ",
     "no column 'nosuch'; valid choices are: a, b"},
    {"CsvInfValue", csv("nm,a\n360,0.1\n600,-inf\n830,0.4\n", "spd/refl.csv"), "spd/refl.csv:3: ", "'-inf'"},
};

const std::vector<Defect> kImage4ubCases = {
    {"Image4ubTruncated", writeFile("tex.image4ub", image4ub(2, 2, 3)), line("loc=\"tex.image4ub\""),
     "needs 24 bytes, the file has 20"},
    {"Image4ubAbsurdSize", writeFile("tex.image4ub", image4ub(65536, 65536, 4)), line("loc=\"tex.image4ub\""),
     "65536x65536 needs 17179869192 bytes, the file has 24"},
    {"Image4ubNegativeSize", writeFile("tex.image4ub", image4ub(-2, 2, 4)), line("loc=\"tex.image4ub\""),
     "invalid size -2x2"},
    {"Image4ubEmptyFile", writeFile("tex.image4ub", ""), line("loc=\"tex.image4ub\""), "too short for its 8-byte header"},
    {"TextureFileIsAFolder", folderAt("tex.image4ub"), line("loc=\"tex.image4ub\""), "tex.image4ub"},
};

// The point light with an IES profile lamp.ies holding `text`.
Make ies(std::string text) { return both(replaceXml(kOmniLight, kIesLight), writeFile("lamp.ies", std::move(text))); }
const std::vector<Defect> kIesCases = {
    {"IesTruncated", ies("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 50\n"),
     "lamp.ies:7: ", "ends after 2 of its 3 candela values"},
    {"IesAbsurdAngleCounts", ies("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 99999 99999 1 2 0 0 0\n1 1 100\n0 45 90\n"),
     "lamp.ies:", "unexpected end of IES data"},
    {"IesAnglesNotAscending", ies("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 90 45\n0\n100 50 0\n"),
     "lamp.ies", "vertical angles are not ascending"},
    {"IesNanCandela", ies("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 nan 0\n"),
     "lamp.ies:7: ", "bad number 'nan'"},
    {"IesCandelaOverflowsFloat",
     ies("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1e30 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 1e20 0\n"), "lamp.ies:7: ",
     "out of range"},
    {"IesWithoutTiltLine", ies("IESNA:LM-63-2002\n1 1000 1 3 1 1 2 0 0 0\n"), "lamp.ies:2: ", "no TILT= line"},
    {"IesFileIsADevice", both(replaceXml(kOmniLight, kIesLight), replaceXml("<ies loc=\"lamp.ies\" />", "<ies loc=\"/dev/zero\" />")),
     line("<light id=\"0\""), "'/dev/zero' is not a regular file"},
};

// An EXR `file` (w x h, channels `names`, every value `v`) whose dataWindow then claims (0,0)-(x1,y1).
Make exrWithDataWindow(std::string file, std::vector<std::string> names, float v, int32_t x1, int32_t y1) {
  return [=](MalformedInput& t) {
    writeRawExr(t.dir_ / file, 2, 2, names, std::vector<float>(4 * names.size(), v));
    patchExrDataWindow(t.dir_ / file, x1, y1);
  };
}
// The wall's texture from `loc` (the loc attribute's value and what follows it).
Make textureLoc(const std::string& loc) { return replaceXml("loc=\"tex.image4ub\"", "loc=\"" + loc); }
const std::vector<Defect> kOiioTextureCases = {
    {"ExrTextureIsGarbage",
     both(writeFile("tex.exr", bytesOf("v/1\x01 not really an EXR file\0\0\0")), textureLoc("tex.exr\"")),
     line("loc=\"tex.exr\""), "tex.exr"},
    {"PngTextureTruncated",
     both(
         [](MalformedInput& t) {
           hf::Image img(16, 16, 3);
           for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = float(i % 7) / 7.0f;
           hf::writeImage((t.dir_ / "tex.png").string(), img);
         },
         both(patchFile("tex.png", truncateTo(1, 2)), textureLoc("tex.png\""))),
     line("loc=\"tex.png\""), "tex.png"},
    {"ExrTextureWithAbsurdDataWindow",
     both(exrWithDataWindow("tex.exr", {"R", "G", "B"}, 0.5f, 999999999, 0), textureLoc("tex.exr\"")),
     line("loc=\"tex.exr\""), "pixels of 3 channels (11444 MiB of pixel data), more than the"},
    {"SpectralExrWithAbsurdDataWindow",
     both(exrWithDataWindow("bands.exr", {"S0.400nm", "S0.500nm", "S0.600nm"}, 0.5f, 999999999, 0),
          textureLoc("bands.exr\" type=\"spectral\"")),
     line("loc=\"bands.exr\""), "bytes left in the file can hold with"},
};

// hydra-fourier convert in.coeffs.exr out.png
const std::string kConvert = "convert in.coeffs.exr out.png";
Make coefficientExr(int w, int h, std::vector<std::string> names, std::vector<float> px) {
  return [=](MalformedInput& t) { writeRawExr(t.dir_ / "in.coeffs.exr", w, h, names, px); };
}
std::vector<std::string> coefficientNames(int n) {
  std::vector<std::string> names;
  for (int k = 0; k < n; ++k) names.push_back("c" + std::to_string(k));
  return names;
}
const std::vector<Defect> kCoefficientExrCases = {
    {"CoefficientExrWithTooManyCoefficients", coefficientExr(1, 1, coefficientNames(65), std::vector<float>(65, 0.1f)),
     "in.coeffs.exr", "coefficient 64 is beyond the largest M+1 = 64", kConvert},
    {"CoefficientExrWithNanCoefficient",
     coefficientExr(2, 1, coefficientNames(3), {0.5f, 0.1f, 0.0f, 0.5f, kNan, 0.0f}), "in.coeffs.exr",
     "channel 'c1' is not finite at pixel (1, 0)", kConvert},
    {"CoefficientExrTruncated",
     both(coefficientExr(16, 16, coefficientNames(3), std::vector<float>(16 * 16 * 3, 0.25f)),
          patchFile("in.coeffs.exr", truncateTo(2, 3))),
     "in.coeffs.exr", "", kConvert},
    {"CoefficientExrWithAbsurdDataWindow",
     exrWithDataWindow("in.coeffs.exr", coefficientNames(3), 0.25f, 1999999999, 0), "in.coeffs.exr: the header declares",
     "pixels of 3 channels", kConvert},
    // OpenEXR allocates what the header declares before reading it (fuzz_exr_coeffs,
    // fuzz_spectral_exr): an attribute larger than the file, or an offset table the file cannot
    // hold, is refused first.
    {"CoefficientExrAttributeLargerThanTheFile",
     both(coefficientExr(2, 2, coefficientNames(3), std::vector<float>(12, 0.25f)),
          patchFile("in.coeffs.exr",
                    [](std::string& b) {
                      const std::string key("compression\0compression\0", 24);
                      const size_t at = b.find(key);
                      ASSERT_NE(at, std::string::npos);
                      const int32_t huge = 1900000000;
                      std::memcpy(&b[at + key.size()], &huge, 4);
                    })),
     "in.coeffs.exr: header attribute 'compression'", "declares 1900000000 bytes", kConvert},
    {"CoefficientExrOffsetTableBeyondTheFile", exrWithDataWindow("in.coeffs.exr", coefficientNames(3), 0.25f, 1, 1999999999),
     "in.coeffs.exr: the header declares", "cannot hold their offset table", kConvert},
    {"CoefficientExrIsAFolder", folderAt("in.coeffs.exr"), "in.coeffs.exr: is a folder", "", kConvert},
};

// ---- glTF 2.0 (.gltf / .glb through tinygltf)
const fs::path kGltfData = fs::path(HF_SOURCE_DIR) / "tests" / "data" / "gltf";
const std::string kRenderGltf = "-in in.gltf -out out.png --quiet";
Make copyOf(fs::path from, std::string to) {
  return [=](MalformedInput& t) { fs::copy_file(from, t.dir_ / to); };
}
// kGltfData/hierarchy.gltf with one text replaced (light values and scene sizes beyond what
// single precision holds; fuzz_gltf found the scale case: the default environment's power,
// ~ radius^2, overflowed).
Make hierarchyWith(std::string from, std::string to) {
  return [=](MalformedInput& t) {
    std::string g = slurp(kGltfData / "hierarchy.gltf");
    replaceOnce(g, from, to);
    spit(t.dir_ / "in.gltf", g);
  };
}
const std::vector<Defect> kGltfCases = {
    {"GltfTruncatedJson",
     both(copyOf(fs::path(HF_SOURCE_DIR) / "scenes" / "gltf_samples" / "Box" / "Box.gltf", "in.gltf"),
          patchFile("in.gltf", truncateTo(1, 2))),
     "in.gltf: ", "cannot load glTF", kRenderGltf},
    {"GlbTruncated",
     both(copyOf(kGltfData / "embedded.glb", "in.glb"),
          patchFile("in.glb", [](std::string& b) { b = b.substr(0, b.size() - 100); })),  // chunk lengths exceed the file
     "in.glb: ", "cannot load glTF", "-in in.glb -out out.png --quiet"},
    {"GltfAccessorCountBeyondItsBufferView", copyOf(kGltfData / "malformed" / "accessor_out_of_range.gltf", "in.gltf"),
     "in.gltf: accessor 0 (POSITION", "need 12000 bytes", kRenderGltf},
    {"GltfNanPosition", copyOf(kGltfData / "malformed" / "nan_position.gltf", "in.gltf"), "in.gltf: accessor 0 (POSITION",
     "is not a finite position", kRenderGltf},
    {"GltfIndexOutOfRange", copyOf(kGltfData / "malformed" / "bad_index.gltf", "in.gltf"), "in.gltf: accessor 1 (indices",
     "is out of range", kRenderGltf},
    {"GltfIsAFolder", folderAt("in.gltf"), "in.gltf: is a folder", "", kRenderGltf},
    {"GltfExternalBufferIsAFolder",
     both(both(copyOf(kGltfData / "textured_box.gltf", "in.gltf"), copyOf(kGltfData / "textured_box.png", "textured_box.png")),
          folderAt("textured_box.bin")),
     "in.gltf: ", "is a folder, not a file", kRenderGltf},
    {"GltfExternalBufferIsADevice",
     both(
         [](MalformedInput& t) {
           std::string g = slurp(kGltfData / "textured_box.gltf");
           replaceOnce(g, "\"textured_box.bin\"", "\"/dev/zero\"");
           spit(t.dir_ / "in.gltf", g);
         },
         copyOf(kGltfData / "textured_box.png", "textured_box.png")),
     "in.gltf: ", "is not a regular file", kRenderGltf},
    {"GltfLightNegativeIntensity", hierarchyWith("\"intensity\": 3.0", "\"intensity\": -1"), "in.gltf: light 0 'bulb'",
     "intensity must be a non-negative number", kRenderGltf},
    {"GltfLightIntensityBeyondFloat", hierarchyWith("\"intensity\": 3.0", "\"intensity\": 1e300"),
     "in.gltf: light 0 'bulb'", "within the single-precision range", kRenderGltf},
    {"GltfLightNegativeRange", hierarchyWith("\"intensity\": 3.0", "\"intensity\": 3.0, \"range\": -2"),
     "in.gltf: light 0 'bulb'", "range must be a positive number", kRenderGltf},
    {"GltfScaleBeyondFloat", hierarchyWith("\"name\": \"floor\",", "\"name\": \"floor\", \"scale\": [1e30, 1e30, 1e30],"),
     "in.gltf: ", "coordinates up to 1e18", kRenderGltf},
};

// Files that change between `validate` (which accepts them) and the render.
Make validated() {
  return [](MalformedInput& t) {
    t.writeScene();
    Result v = t.run("validate scene.xml");
    ASSERT_EQ(v.status, 0) << v.err;
  };
}
const std::vector<Defect> kChangedAfterValidateCases = {
    {"MeshTruncatedAfterValidate",
     both(validated(), patchFile("quad.vsgf", [](std::string& b) { b = b.substr(0, 40); })), line("loc=\"quad.vsgf\""),
     "truncated .vsgf"},
    {"SpectrumReplacedByAFolderAfterValidate", both(validated(), folderAt("spd/white.spd")),
     line("loc=\"spd/white.spd\""), "spd/white.spd"},
};

class MalformedInputCase : public MalformedInput, public ::testing::WithParamInterface<Defect> {};

std::string caseName(const ::testing::TestParamInfo<Defect>& info) { return info.param.name; }

}  // namespace

TEST_P(MalformedInputCase, FailsWithOneLocatedMessage) {
  const Defect& d = GetParam();
  d.make(*this);
  if (HasFatalFailure()) return;
  const std::string where = d.where.sceneLine ? at(d.where.text) : d.where.text;
  if (d.args.empty()) {
    expectRejected(where, d.what);
  } else {
    expectFails(d.args, where, d.what, "out.png");
  }
}

INSTANTIATE_TEST_SUITE_P(SceneXml, MalformedInputCase, ::testing::ValuesIn(kSceneXmlCases), caseName);
INSTANTIATE_TEST_SUITE_P(Vsgf, MalformedInputCase, ::testing::ValuesIn(kVsgfCases), caseName);
INSTANTIATE_TEST_SUITE_P(Spd, MalformedInputCase, ::testing::ValuesIn(kSpdCases), caseName);
INSTANTIATE_TEST_SUITE_P(Csv, MalformedInputCase, ::testing::ValuesIn(kCsvCases), caseName);
INSTANTIATE_TEST_SUITE_P(Image4ub, MalformedInputCase, ::testing::ValuesIn(kImage4ubCases), caseName);
INSTANTIATE_TEST_SUITE_P(Ies, MalformedInputCase, ::testing::ValuesIn(kIesCases), caseName);
INSTANTIATE_TEST_SUITE_P(OiioTexture, MalformedInputCase, ::testing::ValuesIn(kOiioTextureCases), caseName);
INSTANTIATE_TEST_SUITE_P(CoefficientExr, MalformedInputCase, ::testing::ValuesIn(kCoefficientExrCases), caseName);
INSTANTIATE_TEST_SUITE_P(Gltf, MalformedInputCase, ::testing::ValuesIn(kGltfCases), caseName);
INSTANTIATE_TEST_SUITE_P(ChangedAfterValidate, MalformedInputCase, ::testing::ValuesIn(kChangedAfterValidateCases),
                         caseName);

// The base scene renders: every failure above is caused by its one defect.
TEST_F(MalformedInput, TheValidBaseSceneRenders) {
  writeScene();
  Result r = run("-in scene.xml -out out.png --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out.png"));
  replaceOnce(xml_, kOmniLight, kIesLight);
  writeScene();
  r = run("-in scene.xml -out ies.png --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "ies.png"));
}

// A texture that changes after `validate`: the render fails, and the previous image is kept.
TEST_F(MalformedInput, TextureResizedAfterValidateKeepsThePreviousImage) {
  writeScene();
  ASSERT_EQ(run("-in scene.xml -out out.png --quiet").status, 0);
  const std::string previous = slurp(dir_ / "out.png");
  ASSERT_EQ(run("validate scene.xml").status, 0);
  spit(dir_ / "tex.image4ub", image4ub(4, 4, 4));  // the header now disagrees with the size
  Result r = run("-in scene.xml -out out.png --quiet");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("hydra-fourier: " + at("loc=\"tex.image4ub\""), 0), 0u) << r.err;
  EXPECT_EQ(slurp(dir_ / "out.png"), previous) << "the previous image must be left as it was";
}
