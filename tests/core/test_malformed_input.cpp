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

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "hydra_core/image.h"
#include "hydra_core/vsgf.h"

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
// .vsgf layout (hydra_core/vsgf.h): 24-byte header, then float4 positions.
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

class MalformedInput : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kExe)) GTEST_SKIP() << "hydra-fourier is not built (" << kExe << ")";
    dir_ = fs::temp_directory_path() / ("hf_malformed_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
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

}  // namespace

// The base scene renders: every failure below is caused by its one defect.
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

// ---- the scene XML
TEST_F(MalformedInput, XmlTruncated) {
  xml_ = xml_.substr(0, xml_.find("<cam_lib>") + 30);
  expectRejected("scene.xml:", "malformed XML");
}
TEST_F(MalformedInput, XmlBinaryGarbage) {
  xml_ = bytesOf("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xfe<<<");
  expectRejected("scene.xml", "");
}
TEST_F(MalformedInput, XmlEmptyFile) {
  xml_.clear();
  expectRejected("scene.xml", "no <scenes><scene>");
}
TEST_F(MalformedInput, SceneIsAFolder) {
  fs::create_directories(dir_ / "folder.xml");
  expectFails("-in folder.xml -out out.png --quiet", "'folder.xml' is a folder", "", "out.png");
}
TEST_F(MalformedInput, SceneFileNameIsNotUtf8) {
  const std::string name = "sc\xe8ne\xff.xml";  // Latin-1 bytes
  spit(dir_ / name, "<scenes>");
  expectFails("-in " + quote(name) + " -out out.png --quiet", "sc\\xe8ne\\xff.xml:", "malformed XML", "out.png");
}
TEST_F(MalformedInput, InstanceMeshIdOutOfRange) {
  replaceOnce(xml_, "mesh_id=\"0\"", "mesh_id=\"7\"");
  expectRejected(at("mesh_id=\"7\""), "mesh_id 7 is not in geometry_lib");
}
TEST_F(MalformedInput, InstanceLightIdDangling) {
  replaceOnce(xml_, "light_id=\"0\"", "light_id=\"3\"");
  expectRejected(at("light_id=\"3\""), "light_id 3 is not in lights_lib");
}
TEST_F(MalformedInput, TextureIdDangling) {
  replaceOnce(xml_, "<texture id=\"0\" type=\"texref\" />", "<texture id=\"9\" type=\"texref\" />");
  expectRejected(at("<texture id=\"9\""), "texture id 9 is not in textures_lib");
}
TEST_F(MalformedInput, SpectrumIdDangling) {
  replaceOnce(xml_, "<spectrum id=\"0\" type=\"ref\" />", "<spectrum id=\"5\" type=\"ref\" />");
  expectRejected(at("<spectrum id=\"5\""), "spectrum id 5 is not in spectra_lib");
}
TEST_F(MalformedInput, DuplicateMeshId) {
  replaceOnce(xml_, "</geometry_lib>", "  <mesh id=\"0\" name=\"again\" type=\"vsgf\" loc=\"quad.vsgf\" />\n</geometry_lib>");
  expectRejected(at("name=\"again\""), "duplicate mesh id 0");
}
TEST_F(MalformedInput, NanInInstanceMatrix) {
  replaceOnce(xml_, "mesh_id=\"0\" matrix=\"1 0", "mesh_id=\"0\" matrix=\"nan 0");
  expectRejected(at("matrix=\"nan"), "non-finite number 'nan'");
}
TEST_F(MalformedInput, InfInCameraPosition) {
  replaceOnce(xml_, "<position>0 0 3</position>", "<position>0 inf 3</position>");
  expectRejected(at("<position>"), "non-finite number 'inf'");
}
TEST_F(MalformedInput, MatrixWithFifteenNumbers) {
  replaceOnce(xml_, "matrix=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\" />\n    <instance_light",
              "matrix=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\" />\n    <instance_light");
  expectRejected(at("0 0 0 0\" />"), "must have 16 numbers, got 15");
}
TEST_F(MalformedInput, MatrixScaleOverflowsToInfinity) {
  replaceOnce(xml_, "mesh_id=\"0\" matrix=\"1 0 0 0", "mesh_id=\"0\" matrix=\"3e38 0 0 3e38");
  expectRejected(at("matrix=\"3e38"), "non-finite");
}
TEST_F(MalformedInput, CameraUpParallelToTheView) {
  replaceOnce(xml_, "<up>0 1 0</up>", "<up>0 0 -2</up>");
  expectRejected(at("<up>"), "camera up vector is zero or parallel to the viewing direction");
}
TEST_F(MalformedInput, IdOutOfTheIntegerRange) {
  replaceOnce(xml_, "mesh_id=\"0\"", "mesh_id=\"4294967296\"");
  expectRejected(at("mesh_id=\"4294967296\""), "out of range");
}
TEST_F(MalformedInput, AbsurdImageSize) {
  replaceOnce(xml_, "<width>8</width>", "<width>2000000000</width>");
  expectRejected(at("<render_settings"), "width");
}
TEST_F(MalformedInput, NegativeTraceDepth) {
  replaceOnce(xml_, "<trace_depth>3</trace_depth>", "<trace_depth>-2</trace_depth>");
  expectRejected(at("<render_settings"), "trace depths must not be negative");
}
TEST_F(MalformedInput, HugeSampleCount) {
  replaceOnce(xml_, "<maxRaysPerPixel>1</maxRaysPerPixel>", "<maxRaysPerPixel>99999999999999</maxRaysPerPixel>");
  expectRejected(at("<maxRaysPerPixel>"), "integer '99999999999999' in <maxRaysPerPixel> is out of range");
}
TEST_F(MalformedInput, UnknownMaterialType) {
  replaceOnce(xml_, "name=\"grey\" type=\"diffuse\"", "name=\"grey\" type=\"difuse\"");
  expectRejected(at("type=\"difuse\""), "unsupported material type 'difuse'");
}
TEST_F(MalformedInput, MeshFileIsAFolder) {
  fs::create_directories(dir_ / "meshdir.vsgf");
  replaceOnce(xml_, "loc=\"quad.vsgf\"", "loc=\"meshdir.vsgf\"");
  expectRejected(at("loc=\"meshdir.vsgf\""), "meshdir.vsgf");
}
TEST_F(MalformedInput, MeshFileNameIsNotUtf8) {
  replaceOnce(xml_, "loc=\"quad.vsgf\"", "loc=\"qu\xe4\xff.vsgf\"");
  expectRejected(at("loc=\"qu"), "qu\\xe4\\xff.vsgf' not found");
}
TEST_F(MalformedInput, MeshFileIsADevice) {
  replaceOnce(xml_, "loc=\"quad.vsgf\"", "loc=\"/dev/zero\"");
  expectRejected(at("loc=\"/dev/zero\""), "/dev/zero");
}

// ---- .vsgf meshes
TEST_F(MalformedInput, VsgfTruncated) {
  std::string b = slurp(dir_ / "quad.vsgf");
  spit(dir_ / "quad.vsgf", b.substr(0, b.size() / 2));
  expectRejected(at("loc=\"quad.vsgf\""), "truncated .vsgf");
}
TEST_F(MalformedInput, VsgfEmptyFile) {
  spit(dir_ / "quad.vsgf", "");
  expectRejected(at("loc=\"quad.vsgf\""), "truncated .vsgf (header");
}
TEST_F(MalformedInput, VsgfVertexCountDisagreesWithFileSize) {
  std::string b = slurp(dir_ / "quad.vsgf");
  uint32_t v = 5000;
  std::memcpy(&b[8], &v, 4);
  spit(dir_ / "quad.vsgf", b);
  expectRejected(at("loc=\"quad.vsgf\""), "header says 5000 vertices");
}
TEST_F(MalformedInput, VsgfAbsurdCounts) {
  std::string b = slurp(dir_ / "quad.vsgf");
  uint32_t v = 0xffffffffu, i = 0xffffffffu;
  std::memcpy(&b[8], &v, 4);
  std::memcpy(&b[12], &i, 4);
  spit(dir_ / "quad.vsgf", b);
  expectRejected(at("loc=\"quad.vsgf\""), "truncated .vsgf");
}
TEST_F(MalformedInput, VsgfIndexOutOfRange) {
  hf::Mesh m = quadMesh();
  std::string b = hf::writeVsgf(m);
  uint32_t bad = 4;
  std::memcpy(&b[vsgfIndicesOffset(m) + 4 * 4], &bad, 4);
  spit(dir_ / "quad.vsgf", b);
  expectRejected(at("loc=\"quad.vsgf\""), "index 4 = 4 is out of range (4 vertices)");
}
TEST_F(MalformedInput, VsgfIndexCountNotMultipleOfThree) {
  std::string b = slurp(dir_ / "quad.vsgf");
  uint32_t i = 5;
  std::memcpy(&b[12], &i, 4);
  spit(dir_ / "quad.vsgf", b);
  expectRejected(at("loc=\"quad.vsgf\""), "index count 5 is not a multiple of 3");
}
TEST_F(MalformedInput, VsgfNanPosition) {
  std::string b = slurp(dir_ / "quad.vsgf");
  float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&b[kVsgfPositions + 16 * 2 + 4], &nan, 4);
  spit(dir_ / "quad.vsgf", b);
  expectRejected(at("loc=\"quad.vsgf\""), "vertex 2 has a non-finite position");
}
TEST_F(MalformedInput, VsgfInfPosition) {
  std::string b = slurp(dir_ / "quad.vsgf");
  float inf = -std::numeric_limits<float>::infinity();
  std::memcpy(&b[kVsgfPositions], &inf, 4);
  spit(dir_ / "quad.vsgf", b);
  expectRejected(at("loc=\"quad.vsgf\""), "vertex 0 has a non-finite position");
}

// ---- .spd spectra
TEST_F(MalformedInput, SpdNanValue) {
  spit(dir_ / "spd" / "white.spd", "360 0.5\n500 nan\n830 0.5\n");
  expectRejected("spd/white.spd:2: ", "'nan' is not");
}
TEST_F(MalformedInput, SpdInfWavelength) {
  spit(dir_ / "spd" / "white.spd", "360 0.5\ninf 0.5\n");
  expectRejected("spd/white.spd:2: ", "wavelength 'inf'");
}
TEST_F(MalformedInput, SpdOverflowingNumber) {
  spit(dir_ / "spd" / "white.spd", "360 0.5\n830 1e39\n");
  expectRejected("spd/white.spd:2: ", "1e39");
}
TEST_F(MalformedInput, SpdDuplicateWavelength) {
  spit(dir_ / "spd" / "white.spd", "360 0.5\n500 0.5\n500 0.6\n830 0.5\n");
  expectRejected("spd/white.spd:3: ", "duplicate wavelength");
}
TEST_F(MalformedInput, SpdDescendingWavelengths) {
  spit(dir_ / "spd" / "white.spd", "360 0.5\n830 0.5\n400 0.5\n");
  expectRejected("spd/white.spd:3: ", "ascending");
}
TEST_F(MalformedInput, SpdEmptyFile) {
  spit(dir_ / "spd" / "white.spd", "");
  expectRejected("spd/white.spd:1: ", "no samples");
}
TEST_F(MalformedInput, SpdThreeFields) {
  spit(dir_ / "spd" / "white.spd", "360 0.5\n400 0.5 0.7\n");
  expectRejected("spd/white.spd:2: ", "found 3 fields");
}
TEST_F(MalformedInput, SpdBinaryGarbage) {
  spit(dir_ / "spd" / "white.spd", bytesOf("\x00\x01\xff\xfe garbage\n\x7f\x80 \x81\n"));
  expectRejected("spd/white.spd:1: ", "not a number");
}
TEST_F(MalformedInput, SpdIsAFolder) {
  fs::remove(dir_ / "spd" / "white.spd");
  fs::create_directories(dir_ / "spd" / "white.spd");
  expectRejected(at("loc=\"spd/white.spd\""), "spd/white.spd");
}

// ---- .csv spectra
TEST_F(MalformedInput, CsvRowWithWrongColumnCount) {
  spit(dir_ / "spd" / "refl.csv", "nm,a,b\n360,0.1,0.2\n500,0.3\n830,0.4,0.5\n");
  replaceOnce(xml_, "loc=\"spd/white.spd\"", "loc=\"spd/refl.csv:b\"");
  expectRejected("spd/refl.csv:3: ", "row has 2 columns, the header has 3");
}
TEST_F(MalformedInput, CsvUnterminatedQuote) {
  spit(dir_ / "spd" / "refl.csv", "nm,\"a\n360,0.1\n");
  replaceOnce(xml_, "loc=\"spd/white.spd\"", "loc=\"spd/refl.csv\"");
  expectRejected("spd/refl.csv:1: ", "unterminated quote");
}
TEST_F(MalformedInput, CsvMissingColumn) {
  spit(dir_ / "spd" / "refl.csv", "nm,a,b\n360,0.1,0.2\n830,0.4,0.5\n");
  replaceOnce(xml_, "loc=\"spd/white.spd\"", "loc=\"spd/refl.csv:nosuch\"");
  expectRejected("spd/refl.csv:1: ", "no column 'nosuch'; valid choices are: a, b");
}
TEST_F(MalformedInput, CsvInfValue) {
  spit(dir_ / "spd" / "refl.csv", "nm,a\n360,0.1\n600,-inf\n830,0.4\n");
  replaceOnce(xml_, "loc=\"spd/white.spd\"", "loc=\"spd/refl.csv\"");
  expectRejected("spd/refl.csv:3: ", "'-inf'");
}

// ---- .image4ub textures
TEST_F(MalformedInput, Image4ubTruncated) {
  spit(dir_ / "tex.image4ub", image4ub(2, 2, 3));
  expectRejected(at("loc=\"tex.image4ub\""), "needs 24 bytes, the file has 20");
}
TEST_F(MalformedInput, Image4ubAbsurdSize) {
  spit(dir_ / "tex.image4ub", image4ub(65536, 65536, 4));
  expectRejected(at("loc=\"tex.image4ub\""), "65536x65536 needs 17179869192 bytes, the file has 24");
}
TEST_F(MalformedInput, Image4ubNegativeSize) {
  spit(dir_ / "tex.image4ub", image4ub(-2, 2, 4));
  expectRejected(at("loc=\"tex.image4ub\""), "invalid size -2x2");
}
TEST_F(MalformedInput, Image4ubEmptyFile) {
  spit(dir_ / "tex.image4ub", "");
  expectRejected(at("loc=\"tex.image4ub\""), "too short for its 8-byte header");
}
TEST_F(MalformedInput, TextureFileIsAFolder) {
  fs::remove(dir_ / "tex.image4ub");
  fs::create_directories(dir_ / "tex.image4ub");
  expectRejected(at("loc=\"tex.image4ub\""), "tex.image4ub");
}

// ---- IES profiles
TEST_F(MalformedInput, IesTruncated) {
  replaceOnce(xml_, kOmniLight, kIesLight);
  spit(dir_ / "lamp.ies", "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 50\n");
  expectRejected("lamp.ies:7: ", "ends after 2 of its 3 candela values");
}
TEST_F(MalformedInput, IesAbsurdAngleCounts) {
  replaceOnce(xml_, kOmniLight, kIesLight);
  spit(dir_ / "lamp.ies", "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 99999 99999 1 2 0 0 0\n1 1 100\n0 45 90\n");
  expectRejected("lamp.ies:", "unexpected end of IES data");
}
TEST_F(MalformedInput, IesAnglesNotAscending) {
  replaceOnce(xml_, kOmniLight, kIesLight);
  spit(dir_ / "lamp.ies", "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 90 45\n0\n100 50 0\n");
  expectRejected("lamp.ies", "vertical angles are not ascending");
}
TEST_F(MalformedInput, IesNanCandela) {
  replaceOnce(xml_, kOmniLight, kIesLight);
  spit(dir_ / "lamp.ies", "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 nan 0\n");
  expectRejected("lamp.ies:7: ", "bad number 'nan'");
}
TEST_F(MalformedInput, IesCandelaOverflowsFloat) {
  replaceOnce(xml_, kOmniLight, kIesLight);
  spit(dir_ / "lamp.ies", "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1e30 3 1 1 2 0 0 0\n1 1 100\n0 45 90\n0\n100 1e20 0\n");
  expectRejected("lamp.ies:7: ", "out of range");
}
TEST_F(MalformedInput, IesWithoutTiltLine) {
  replaceOnce(xml_, kOmniLight, kIesLight);
  spit(dir_ / "lamp.ies", "IESNA:LM-63-2002\n1 1000 1 3 1 1 2 0 0 0\n");
  expectRejected("lamp.ies:2: ", "no TILT= line");
}
TEST_F(MalformedInput, IesFileIsADevice) {
  replaceOnce(xml_, kOmniLight, kIesLight);
  replaceOnce(xml_, "<ies loc=\"lamp.ies\" />", "<ies loc=\"/dev/zero\" />");
  expectRejected(at("<light id=\"0\""), "'/dev/zero' is not a regular file");
}

// ---- image textures through OpenImageIO (EXR, PNG)
TEST_F(MalformedInput, ExrTextureIsGarbage) {
  spit(dir_ / "tex.exr", bytesOf("v/1\x01 not really an EXR file\0\0\0"));
  replaceOnce(xml_, "loc=\"tex.image4ub\"", "loc=\"tex.exr\"");
  expectRejected(at("loc=\"tex.exr\""), "tex.exr");
}
TEST_F(MalformedInput, PngTextureTruncated) {
  hf::Image img(16, 16, 3);
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = float(i % 7) / 7.0f;
  hf::writeImage((dir_ / "tex.png").string(), img);
  std::string b = slurp(dir_ / "tex.png");
  spit(dir_ / "tex.png", b.substr(0, b.size() / 2));
  replaceOnce(xml_, "loc=\"tex.image4ub\"", "loc=\"tex.png\"");
  expectRejected(at("loc=\"tex.png\""), "tex.png");
}
TEST_F(MalformedInput, ExrTextureWithAbsurdDataWindow) {
  writeRawExr(dir_ / "tex.exr", 2, 2, {"R", "G", "B"}, std::vector<float>(12, 0.5f));
  patchExrDataWindow(dir_ / "tex.exr", 999999999, 0);
  replaceOnce(xml_, "loc=\"tex.image4ub\"", "loc=\"tex.exr\"");
  expectRejected(at("loc=\"tex.exr\""), "cannot open image");
}
TEST_F(MalformedInput, SpectralExrWithAbsurdDataWindow) {
  writeRawExr(dir_ / "bands.exr", 2, 2, {"S0.400nm", "S0.500nm", "S0.600nm"}, std::vector<float>(12, 0.5f));
  patchExrDataWindow(dir_ / "bands.exr", 999999999, 0);
  replaceOnce(xml_, "loc=\"tex.image4ub\"", "loc=\"bands.exr\" type=\"spectral\"");
  expectRejected(at("loc=\"bands.exr\""), "cannot open spectral image");
}

// ---- coefficient EXRs (hydra-fourier convert)
TEST_F(MalformedInput, CoefficientExrWithTooManyCoefficients) {
  std::vector<std::string> names;
  for (int k = 0; k < 65; ++k) names.push_back("c" + std::to_string(k));
  writeRawExr(dir_ / "in.coeffs.exr", 1, 1, names, std::vector<float>(65, 0.1f));
  expectFails("convert in.coeffs.exr out.png", "in.coeffs.exr", "coefficient 64 is beyond the largest M+1 = 64", "out.png");
}
TEST_F(MalformedInput, CoefficientExrWithNanCoefficient) {
  writeRawExr(dir_ / "in.coeffs.exr", 2, 1, {"c0", "c1", "c2"},
              {0.5f, 0.1f, 0.0f, 0.5f, std::numeric_limits<float>::quiet_NaN(), 0.0f});
  expectFails("convert in.coeffs.exr out.png", "in.coeffs.exr", "channel 'c1' is not finite at pixel (1, 0)", "out.png");
}
TEST_F(MalformedInput, CoefficientExrTruncated) {
  writeRawExr(dir_ / "in.coeffs.exr", 16, 16, {"c0", "c1", "c2"}, std::vector<float>(16 * 16 * 3, 0.25f));
  std::string b = slurp(dir_ / "in.coeffs.exr");
  spit(dir_ / "in.coeffs.exr", b.substr(0, b.size() * 2 / 3));
  expectFails("convert in.coeffs.exr out.png", "in.coeffs.exr", "", "out.png");
}
TEST_F(MalformedInput, CoefficientExrWithAbsurdDataWindow) {
  writeRawExr(dir_ / "in.coeffs.exr", 2, 2, {"c0", "c1", "c2"}, std::vector<float>(12, 0.25f));
  patchExrDataWindow(dir_ / "in.coeffs.exr", 1999999999, 0);
  expectFails("convert in.coeffs.exr out.png", "in.coeffs.exr: cannot open image", "", "out.png");
}
// OpenEXR allocates what the header declares before reading it (fuzz_exr_coeffs, fuzz_spectral_exr):
// an attribute larger than the file, or an offset table the file cannot hold, is refused first.
TEST_F(MalformedInput, CoefficientExrAttributeLargerThanTheFile) {
  writeRawExr(dir_ / "in.coeffs.exr", 2, 2, {"c0", "c1", "c2"}, std::vector<float>(12, 0.25f));
  std::string b = slurp(dir_ / "in.coeffs.exr");
  const std::string key("compression\0compression\0", 24);
  const size_t at = b.find(key);
  ASSERT_NE(at, std::string::npos);
  const int32_t huge = 1900000000;
  std::memcpy(&b[at + key.size()], &huge, 4);
  spit(dir_ / "in.coeffs.exr", b);
  expectFails("convert in.coeffs.exr out.png", "in.coeffs.exr: header attribute 'compression'", "declares 1900000000 bytes",
              "out.png");
}
TEST_F(MalformedInput, CoefficientExrOffsetTableBeyondTheFile) {
  writeRawExr(dir_ / "in.coeffs.exr", 2, 2, {"c0", "c1", "c2"}, std::vector<float>(12, 0.25f));
  patchExrDataWindow(dir_ / "in.coeffs.exr", 1, 1999999999);
  expectFails("convert in.coeffs.exr out.png", "in.coeffs.exr: the header declares", "cannot hold their offset table",
              "out.png");
}
TEST_F(MalformedInput, CoefficientExrIsAFolder) {
  fs::create_directories(dir_ / "in.coeffs.exr");
  expectFails("convert in.coeffs.exr out.png", "in.coeffs.exr: is a folder", "", "out.png");
}

// ---- glTF 2.0 (.gltf / .glb through tinygltf)
namespace {
const fs::path kGltfData = fs::path(HF_SOURCE_DIR) / "tests" / "data" / "gltf";
}
TEST_F(MalformedInput, GltfTruncatedJson) {
  const std::string b = slurp(fs::path(HF_SOURCE_DIR) / "scenes" / "gltf_samples" / "Box" / "Box.gltf");
  spit(dir_ / "in.gltf", b.substr(0, b.size() / 2));
  expectFails("-in in.gltf -out out.png --quiet", "in.gltf: ", "cannot load glTF", "out.png");
}
TEST_F(MalformedInput, GlbTruncated) {
  const std::string b = slurp(kGltfData / "embedded.glb");
  spit(dir_ / "in.glb", b.substr(0, b.size() - 100));  // the chunk lengths now exceed the file
  expectFails("-in in.glb -out out.png --quiet", "in.glb: ", "cannot load glTF", "out.png");
}
TEST_F(MalformedInput, GltfAccessorCountBeyondItsBufferView) {
  fs::copy_file(kGltfData / "malformed" / "accessor_out_of_range.gltf", dir_ / "in.gltf");
  expectFails("-in in.gltf -out out.png --quiet", "in.gltf: accessor 0 (POSITION", "need 12000 bytes", "out.png");
}
TEST_F(MalformedInput, GltfNanPosition) {
  fs::copy_file(kGltfData / "malformed" / "nan_position.gltf", dir_ / "in.gltf");
  expectFails("-in in.gltf -out out.png --quiet", "in.gltf: accessor 0 (POSITION", "is not a finite position", "out.png");
}
TEST_F(MalformedInput, GltfIndexOutOfRange) {
  fs::copy_file(kGltfData / "malformed" / "bad_index.gltf", dir_ / "in.gltf");
  expectFails("-in in.gltf -out out.png --quiet", "in.gltf: accessor 1 (indices", "is out of range", "out.png");
}
TEST_F(MalformedInput, GltfIsAFolder) {
  fs::create_directories(dir_ / "in.gltf");
  expectFails("-in in.gltf -out out.png --quiet", "in.gltf: is a folder", "", "out.png");
}
TEST_F(MalformedInput, GltfExternalBufferIsAFolder) {
  fs::copy_file(kGltfData / "textured_box.gltf", dir_ / "in.gltf");
  fs::copy_file(kGltfData / "textured_box.png", dir_ / "textured_box.png");
  fs::create_directories(dir_ / "textured_box.bin");
  expectFails("-in in.gltf -out out.png --quiet", "in.gltf: ", "is a folder, not a file", "out.png");
}
TEST_F(MalformedInput, GltfExternalBufferIsADevice) {
  std::string g = slurp(kGltfData / "textured_box.gltf");
  replaceOnce(g, "\"textured_box.bin\"", "\"/dev/zero\"");
  spit(dir_ / "in.gltf", g);
  fs::copy_file(kGltfData / "textured_box.png", dir_ / "textured_box.png");
  expectFails("-in in.gltf -out out.png --quiet", "in.gltf: ", "is not a regular file", "out.png");
}

// Light values and scene sizes beyond what single precision holds (fuzz_gltf found the scale case:
// the default environment's power, ~ radius^2, overflowed).
TEST_F(MalformedInput, GltfLightsAndScaleOutOfRange) {
  struct Case {
    std::string from, to, where, what;
  };
  const std::vector<Case> cases = {
      {"\"intensity\": 3.0", "\"intensity\": -1", "in.gltf: light 0 'bulb'", "intensity must be a non-negative number"},
      {"\"intensity\": 3.0", "\"intensity\": 1e300", "in.gltf: light 0 'bulb'", "within the single-precision range"},
      {"\"intensity\": 3.0", "\"intensity\": 3.0, \"range\": -2", "in.gltf: light 0 'bulb'", "range must be a positive number"},
      {"\"name\": \"floor\",", "\"name\": \"floor\", \"scale\": [1e30, 1e30, 1e30],", "in.gltf: ", "coordinates up to 1e18"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    std::string g = slurp(kGltfData / "hierarchy.gltf");
    replaceOnce(g, c.from, c.to);
    spit(dir_ / "in.gltf", g);
    expectFails("-in in.gltf -out out.png --quiet", c.where, c.what, "out.png");
  }
}

// ---- files that change between `validate` and the render
TEST_F(MalformedInput, MeshTruncatedAfterValidate) {
  writeScene();
  Result v = run("validate scene.xml");
  ASSERT_EQ(v.status, 0) << v.err;
  std::string b = slurp(dir_ / "quad.vsgf");
  spit(dir_ / "quad.vsgf", b.substr(0, 40));
  expectFails("-in scene.xml -out out.png --quiet", at("loc=\"quad.vsgf\""), "truncated .vsgf", "out.png");
}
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
TEST_F(MalformedInput, SpectrumReplacedByAFolderAfterValidate) {
  writeScene();
  ASSERT_EQ(run("validate scene.xml").status, 0);
  fs::remove(dir_ / "spd" / "white.spd");
  fs::create_directories(dir_ / "spd" / "white.spd");
  expectFails("-in scene.xml -out out.png --quiet", at("loc=\"spd/white.spd\""), "spd/white.spd", "out.png");
}
