// The plugin registries: every plugin that ships registers itself by name (one line in its own
// file), and the core creates plugins by name with a clear error for an unknown one.
#include <gtest/gtest.h>

#include "materials/glossy_lobe.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "hydra_core/render/integrator.h"
#include "hydra_core/shading/light.h"
#include "hydra_core/shading/material.h"
#include "tests/core/cli_util.h"

using namespace hf;
using namespace hf::test;

namespace {
bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}
}  // namespace

TEST(Registry, ListsRegisteredIntegrators) {
  auto names = IntegratorRegistry::instance().names();
  for (const char* n : {"rgb", "spectral", "spec32", "spectral_cv"}) EXPECT_TRUE(contains(names, n)) << n;
  std::cout << "integrators: " << joinNames(names) << "\n";
}

TEST(Registry, ListsRegisteredMaterialsLightsCommands) {
  auto mats = MaterialRegistry::instance().names();
  for (const char* n : {"diffuse", "rough_conductor", "hydra_material", "hydra_blend"}) EXPECT_TRUE(contains(mats, n)) << n;
  auto lights = LightRegistry::instance().names();
  for (const char* n : {"area", "point", "directional", "sky"}) EXPECT_TRUE(contains(lights, n)) << n;
  std::cout << "materials: " << joinNames(mats) << "\nlights: " << joinNames(lights) << "\n";
}

TEST(Registry, ListsTheLegacyGlossyLobes) {
  auto lobes = GlossyLobeRegistry::instance().names();
  for (const char* n : {"phong", "torranse_sparrow", "beckmann", "ggx", "trggx"}) EXPECT_TRUE(contains(lobes, n)) << n;
  EXPECT_EQ(lobes.size(), 5u);
}

TEST(Registry, UnknownNameNamesTheValidChoices) {
  ParamSet p;
  try {
    IntegratorRegistry::instance().create("integrator", "no_such_integrator", SourceLoc{"scene.xml", 12}, p);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("scene.xml:12"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no_such_integrator"), std::string::npos) << msg;
    EXPECT_NE(msg.find("spectral"), std::string::npos) << msg;
  }
}

TEST(Params, TypedGettersAndStrictness) {
  ParamSet p;
  p.set("mode", "naivept", {"a.xml", 3});
  p.set("spp", "12", {"a.xml", 4});
  p.set("typo", "1", {"a.xml", 5});
  EXPECT_EQ(p.getEnum("mode", {"mispt", "naivept", "shadowpt"}, "mispt"), "naivept");
  EXPECT_EQ(p.getInt("spp", 1), 12);
  EXPECT_FLOAT_EQ(p.getFloat("absent", 2.5f), 2.5f);
  try {
    p.checkUnused("integrator 'x'");
    FAIL() << "expected an error for 'typo'";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("a.xml:5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("typo"), std::string::npos) << msg;
    EXPECT_NE(msg.find("mode"), std::string::npos) << msg;  // lists the valid names
  }
  ParamSet bad;
  bad.set("spp", "twelve", {"b.xml", 9});
  EXPECT_THROW(bad.getInt("spp", 1), Error);
  bad.set("mode", "fastpt", {"b.xml", 10});
  EXPECT_THROW(bad.getEnum("mode", {"mispt"}, "mispt"), Error);
}

// The executable's --list-plugins names, section by section ("integrators:", then "  name  text").
std::map<std::string, std::set<std::string>> listedPlugins(const std::string& listing) {
  std::map<std::string, std::set<std::string>> out;
  std::string section;
  std::istringstream in(listing);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != ' ' && line.back() == ':') section = line.substr(0, line.size() - 1);
    else if (line.rfind("  ", 0) == 0 && !section.empty()) {
      std::istringstream w(line);
      std::string name;
      w >> name;
      if (name != "(none)") out[section].insert(name);
    }
  }
  return out;
}

std::set<std::string> asSet(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

// The executable registers the same integrators, materials and lights as the libraries the tests
// link, and its commands (which live only in the executable) are the documented ones, each of them
// answering --help.
TEST_F(CliTest, ExecutableListsTheSamePluginsAndEveryCommand) {
  Result r = run("--list-plugins");
  ASSERT_EQ(r.status, 0) << r.err;
  auto listed = listedPlugins(r.out);
  EXPECT_EQ(listed["integrators"], asSet(IntegratorRegistry::instance().names())) << r.out;
  // tests_core registers test-only materials of its own (loader_test_mat, ...): the executable has all
  // others and no more.
  std::set<std::string> materials;
  for (const std::string& m : MaterialRegistry::instance().names())
    if (m.find("_test_") == std::string::npos) materials.insert(m);
  EXPECT_EQ(listed["materials"], materials) << r.out;
  EXPECT_EQ(listed["lights"], asSet(LightRegistry::instance().names())) << r.out;
  const std::set<std::string> commands = {"compare", "convert", "cv-chart", "make-spectral-texture", "merge",
                                          "spectral-texture-table", "spectrum", "train-fresnel", "validate"};
  EXPECT_EQ(listed["commands"], commands) << r.out;
  for (const std::string& c : listed["commands"]) {
    Result h = run(c + " --help");
    EXPECT_EQ(h.status, 0) << c << " --help: " << h.err;
    EXPECT_NE((h.out + h.err).find(c), std::string::npos) << c << " --help does not name the command";
  }
}
