// The hydra-fourier executable with glTF input: render, convert (and the converted scene's render
// equal to the direct one, bit for bit, through the command line), camera choice and refusal,
// -settings, --no-default-light, unsupported required extensions; failures write nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "hydra_core/film/image.h"
#include "scene_io/image/image_files.h"

namespace fs = std::filesystem;

namespace {

const std::string kExe = HF_BINARY_DIR "/tools/hydra-fourier";
const std::string kData = HF_SOURCE_DIR "/tests/data/gltf/";

struct CliRun {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class GltfCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kExe)) GTEST_SKIP() << "hydra-fourier is not built (" << kExe << ")";
    dir_ = fs::temp_directory_path() /
           ("hf_test_gltf_cli_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  CliRun run(const std::string& args) {
    std::string cmd = "cd '" + dir_.string() + "' && '" + kExe + "' " + args + " >stdout.txt 2>stderr.txt";
    int s = std::system(cmd.c_str());
    CliRun r;
    r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    r.out = slurp(dir_ / "stdout.txt");
    r.err = slurp(dir_ / "stderr.txt");
    return r;
  }
  fs::path dir_;
};

const std::string kSmall = " -spp 2 -width 16 -height 12 --quiet ";

}  // namespace

TEST_F(GltfCli, RendersAGlbAndItsConversionIdentically) {
  CliRun a = run("-in " + kData + "embedded.glb -out direct.exr" + kSmall);
  ASSERT_EQ(a.status, 0) << a.err;
  CliRun c = run("convert " + kData + "embedded.glb conv --quiet");
  ASSERT_EQ(c.status, 0) << c.err;
  ASSERT_TRUE(fs::exists(dir_ / "conv" / "scene.xml"));
  EXPECT_TRUE(fs::exists(dir_ / "conv" / "meshes" / "0.vsgf"));
  EXPECT_TRUE(fs::exists(dir_ / "conv" / "textures"));
  CliRun b = run("-in conv/scene.xml -out hydra.exr" + kSmall);
  ASSERT_EQ(b.status, 0) << b.err;
  hf::Image x = hf::readImage((dir_ / "direct.exr").string()), y = hf::readImage((dir_ / "hydra.exr").string());
  ASSERT_EQ(x.data.size(), y.data.size());
  EXPECT_TRUE(x.data == y.data);
  double sum = 0;
  for (float v : x.data) sum += v;
  EXPECT_GT(sum, 0.0);
}

TEST_F(GltfCli, CameraByNameAndIndexOrthographicRefused) {
  EXPECT_EQ(run("-in " + kData + "cameras.gltf -out p.png --camera Persp" + kSmall).status, 0);
  CliRun o = run("-in " + kData + "cameras.gltf -out o.png -cam_id 1" + kSmall);
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.err.find("orthographic"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "o.png"));
  CliRun n = run("-in " + kData + "cameras.gltf -out n.png --camera Nope" + kSmall);
  EXPECT_EQ(n.status, 1);
  EXPECT_NE(n.err.find("'Persp'"), std::string::npos) << n.err;
  // Hydra XML scenes keep refusing other cameras and glTF-only options
  EXPECT_EQ(run("-in " + std::string(HF_SOURCE_DIR) + "/scenes/cornell/cornell.xml --camera X" + kSmall).status, 2);
}

TEST_F(GltfCli, SettingsFileAndNoDefaultLight) {
  {
    std::ofstream f(dir_ / "s.xml");
    f << "<render_settings><width val=\"20\"/><height>10</height><maxRaysPerPixel val=\"1\"/>"
         "<integrator type=\"rgb\"/></render_settings>\n";
  }
  CliRun r = run("-in " + kData + "textured_box.gltf -out s.exr -settings s.xml --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  hf::Image img = hf::readImage((dir_ / "s.exr").string());
  EXPECT_EQ(img.width, 20);
  EXPECT_EQ(img.height, 10);
  // without the default environment the unlit box scene is black
  CliRun d = run("-in " + kData + "textured_box.gltf -out dark.exr --no-default-light" + kSmall);
  ASSERT_EQ(d.status, 0) << d.err;
  hf::Image dark = hf::readImage((dir_ / "dark.exr").string());
  double sum = 0;
  for (float v : dark.data) sum += v;
  EXPECT_EQ(sum, 0.0);
  {
    std::ofstream f(dir_ / "bad.xml");
    f << "<render_settings>\n  <widht val=\"20\"/>\n</render_settings>\n";
  }
  // A setting nothing reads: as in a scene's <render_settings>, a located warning naming the
  // nearest known setting, and an error under --strict that writes nothing.
  CliRun b = run("-in " + kData + "textured_box.gltf -out b.png -settings bad.xml --quiet -spp 1");
  EXPECT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.err.find("bad.xml:2: warning: render setting <widht> is not known"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("did you mean <width>?"), std::string::npos) << b.err;
  CliRun bs = run("-in " + kData + "textured_box.gltf -out bs.png -settings bad.xml --quiet --strict");
  EXPECT_EQ(bs.status, 1);
  EXPECT_NE(bs.err.find("bad.xml:2"), std::string::npos) << bs.err;
  EXPECT_NE(bs.err.find("widht"), std::string::npos) << bs.err;
  EXPECT_FALSE(fs::exists(dir_ / "bs.png"));
  // The same checks as a scene's settings: a zero size is an error at the element's line.
  {
    std::ofstream f(dir_ / "zero.xml");
    f << "<render_settings>\n  <width val=\"0\"/>\n</render_settings>\n";
  }
  CliRun z = run("-in " + kData + "textured_box.gltf -out z.png -settings zero.xml --quiet");
  EXPECT_EQ(z.status, 1);
  EXPECT_NE(z.err.find("zero.xml:1"), std::string::npos) << z.err;
  EXPECT_NE(z.err.find("width and height must be positive"), std::string::npos) << z.err;
}

TEST_F(GltfCli, MalformedAndUnsupportedAreErrorsThatWriteNothing) {
  CliRun r = run("-in " + kData + "malformed/required_extension.gltf -out x.png" + kSmall);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("KHR_draco_mesh_compression"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  CliRun w = run("-in " + kData + "malformed/optional_extension.gltf -out w.png -spp 1 -width 8 -height 8");
  EXPECT_EQ(w.status, 0) << w.err;
  EXPECT_NE(w.err.find("warning: optional extension EXT_optional_thing"), std::string::npos) << w.err;
  CliRun c = run("convert " + kData + "malformed/bad_index.gltf out --quiet");
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.err.find("index 7"), std::string::npos) << c.err;
}
