// Every ```xml block of README.md and docs/*.md is a tested scene or scene fragment, so that the
// documentation cannot show what the loader rejects.
//
// Convention: a block is either a complete scene (it has <scenes>), or consists of top-level
// elements of one kind that the test places into a minimal scene (a diffuse sphere under a sky and
// a point light, docs_util.h):
//   <material>…           each one on the sphere (ids it references — <spectrum id>, <texture id>,
//                         <bsdf_1 id>/<bsdf_2 id>, node_top/node_bottom — are provided: flat
//                         spectra, a 4x4 PNG, diffuse materials);
//   <texture>…            textures_lib entries, each one on the sphere's reflectance; every file
//                         its loc names is created (a spectral EXR for .exr, band images for a
//                         folder, a PNG otherwise);
//   <light>…              added to lights_lib with an instance_light each;
//   <integrator>, <render_settings>, <render_lib>: the scene's render settings.
// Each is loaded, its integrator built (unknown parameters fail), and rendered at 8x8, 2 spp
// (materials and textures also with the fourier integrator). Every block must be classified and
// rendered as many times as its kind asks: a block that nothing renders fails. A block that is
// deliberately not a valid scene must be written as ```text instead; a ``` block that is never
// closed fails too.
#include <gtest/gtest.h>
#include <unistd.h>

#include <pugixml.hpp>

#include "tests/integrators/render_util.h"
#include "tests/scenes/docs_util.h"

using namespace hf;
using namespace hf::test;

namespace {

std::string nodeXml(const pugi::xml_node& n) {
  std::ostringstream s;
  n.print(s, "", pugi::format_raw);
  return s.str();
}

// Ids of elements named `name` (with an id attribute) anywhere below n.
std::set<int> referencedIds(const pugi::xml_node& n, const char* name) {
  std::set<int> ids;
  for (pugi::xpath_node x : n.select_nodes((std::string(".//") + name + "[@id]").c_str())) ids.insert(x.node().attribute("id").as_int());
  return ids;
}

struct SnippetRun {
  fs::path dir;
  int* renders = nullptr;  // counts the renders attempted (each integrator of each scene)
  explicit SnippetRun(const std::string& tag, int* counter = nullptr) : renders(counter) {
    dir = fs::temp_directory_path() / ("hf_docs_" + std::to_string(::getpid()) + "_" + tag);
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~SnippetRun() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  // Writes the scene and renders it with the scene's integrator and, if asked, with fourier.
  void render(const std::string& xml, const std::string& where, bool alsoFourier) {
    std::ofstream(dir / "scene.xml") << xml;
    std::vector<std::string> integrators = {""};  // "": the scene's own
    if (alsoFourier) integrators.push_back("fourier");
    for (const auto& integ : integrators) {
      if (renders) ++*renders;
      try {
        Rendered r = renderSceneFile(dir / "scene.xml", integ);
        EXPECT_TRUE(allFinite(r.image)) << where << " (" << r.description << ")";
      } catch (const std::exception& e) {
        ADD_FAILURE() << where << ": the documented XML does not render" << (integ.empty() ? "" : " with " + integ) << ": "
                      << e.what() << "\n--- scene ---\n" << xml;
      }
    }
  }
};

void provideReferences(const pugi::xml_node& root, MiniScene& m, const fs::path& dir, int exceptMaterial) {
  for (int id : referencedIds(root, "spectrum"))
    m.spectra += "<spectrum id=\"" + std::to_string(id) + "\" name=\"s" + std::to_string(id) + "\" value=\"360 1.2 830 1.4\"/>";
  bool png = false;
  for (int id : referencedIds(root, "texture")) {
    m.textures += "<texture id=\"" + std::to_string(id) + "\" name=\"t" + std::to_string(id) + "\" loc=\"tex.png\"/>";
    png = true;
  }
  if (png) writeSmallPng(dir / "tex.png");
  std::set<int> mats = referencedIds(root, "bsdf_1"), m2 = referencedIds(root, "bsdf_2");
  mats.insert(m2.begin(), m2.end());
  for (const char* a : {"node_top", "node_bottom"})  // hydra_blend's children
    if (pugi::xml_attribute at = root.attribute(a)) mats.insert(at.as_int());
  for (int id : mats)
    if (id != exceptMaterial)
      m.materials += "<material id=\"" + std::to_string(id) + "\" name=\"child" + std::to_string(id) +
                     "\" type=\"diffuse\"><reflectance val=\"0." + std::to_string(3 + id % 5) + "\"/></material>";
}

// Creates the files a textures_lib entry names.
void provideTextureFiles(const pugi::xml_node& t, const fs::path& dir) {
  std::string loc = t.attribute("loc").as_string();
  if (loc.empty()) return;
  fs::path p = dir / loc;
  if (!loc.empty() && loc.back() == '/') {
    fs::create_directories(p);
    if (t.child("band")) {
      for (pugi::xml_node b : t.children("band")) writeSmallPng(p / b.attribute("loc").as_string());
    } else {
      for (const char* f : {"band_400nm.png", "band_550nm.png", "band_700nm.png"}) writeSmallPng(p / f);
    }
  } else if (p.extension() == ".exr") {
    fs::create_directories(p.parent_path());
    writeSpectralExr(p);
  } else {
    fs::create_directories(p.parent_path());
    writeSmallPng(p);
  }
}

}  // namespace

// The pages that document XML must show it: each has xml blocks, and the docs have no fence that
// hides a block (an unclosed ```).
TEST(DocsSnippets, ThereAreSnippetsToTest) {
  std::vector<std::string> problems;
  const std::vector<Snippet> all = xmlSnippets(&problems);
  for (const auto& p : problems) ADD_FAILURE() << p;
  std::map<std::string, int> perFile;
  for (const Snippet& s : all) ++perFile[s.file];
  for (const char* page : {"docs/scene-format.md", "docs/materials.md", "docs/integrators.md", "docs/textures.md", "docs/cli.md"}) {
    EXPECT_TRUE(fs::exists(fs::path(HF_SOURCE_DIR) / page)) << page << " does not exist";
    EXPECT_GE(perFile[page], 1) << page << " has no ```xml example";
  }
  // Every registered material type has an example on the materials page.
  std::set<std::string> shown;
  for (const Snippet& s : all) {
    if (s.file != "docs/materials.md") continue;
    pugi::xml_document doc;
    if (!doc.load_string(s.xml.c_str(), pugi::parse_default | pugi::parse_fragment)) continue;  // reported by the next test
    for (pugi::xpath_node m : doc.select_nodes("//material[@type]")) shown.insert(m.node().attribute("type").value());
  }
  for (const auto& type : MaterialRegistry::instance().names())
    EXPECT_TRUE(shown.count(type)) << "docs/materials.md has no ```xml example of material type '" << type << "'";
}

namespace {

// Loads and renders one block; returns how many renders it needs (0: it was not classified).
int renderSnippet(const Snippet& s, int n, int& renders) {
  pugi::xml_document doc;
  pugi::xml_parse_result pr = doc.load_string(s.xml.c_str(), pugi::parse_default | pugi::parse_fragment);
  if (!pr) {
    ADD_FAILURE() << s.where() << ": not well-formed XML: " << pr.description();
    return 0;
  }
  std::set<std::string> kinds;
  for (pugi::xml_node c : doc.children())
    if (c.type() == pugi::node_element) kinds.insert(c.name());
  if (kinds.empty()) {
    ADD_FAILURE() << s.where() << ": an xml block without an element";
    return 0;
  }
  SnippetRun run("s" + std::to_string(n), &renders);
  if (kinds.count("scenes")) {  // a complete scene
    run.render(s.xml, s.where(), false);
    return 1;
  }
  if (kinds.size() != 1) {
    ADD_FAILURE() << s.where() << ": a fragment must have top-level elements of one kind";
    return 0;
  }
  const std::string kind = *kinds.begin();
  MiniScene m;
  int expected = 0;
  if (kind == "material") {
    int k = 0;
    for (pugi::xml_node mat : doc.children("material")) {
      MiniScene mm;
      mm.materials = nodeXml(mat);
      mm.sphereMaterial = mat.attribute("id").as_int();
      provideReferences(mat, mm, run.dir, mm.sphereMaterial);
      run.render(mm.xml(), s.where() + " (material " + std::to_string(k++) + ")", true);
      expected += 2;
    }
  } else if (kind == "texture") {
    int k = 0;
    for (pugi::xml_node t : doc.children("texture")) {  // each alone (they may be alternatives)
      SnippetRun one("s" + std::to_string(n) + "_" + std::to_string(k++), &renders);
      provideTextureFiles(t, one.dir);
      MiniScene mm;
      mm.textures = nodeXml(t);
      mm.materials = "<material id=\"0\" name=\"m\" type=\"diffuse\"><reflectance val=\"1\"><texture id=\"" +
                     std::string(t.attribute("id").as_string()) + "\" type=\"texref\"/></reflectance></material>";
      one.render(mm.xml(), s.where() + " (texture " + t.attribute("id").as_string() + ")", true);
      expected += 2;
    }
  } else if (kind == "light") {
    m.lights = s.xml;
    m.lightInstances.clear();
    int k = 0;
    for (pugi::xml_node l : doc.children("light"))
      m.lightInstances += "<instance_light id=\"" + std::to_string(k++) + "\" light_id=\"" + l.attribute("id").as_string() +
                          "\" matrix=\"1 0 0 0 0 1 0 2 0 0 1 2 0 0 0 1\"/>";
    provideReferences(doc, m, run.dir, -1);
    run.render(m.xml(), s.where(), false);
    expected = 1;
  } else if (kind == "integrator") {
    m.render = R"(<render_settings type="HydraModern" id="0"><width>8</width><height>8</height>)" + s.xml + "</render_settings>";
    run.render(m.xml(), s.where(), false);
    expected = 1;
  } else if (kind == "render_settings") {
    m.render = s.xml;
    run.render(m.xml(), s.where(), false);
    expected = 1;
  } else if (kind == "render_lib") {
    m.render = nodeXml(doc.child("render_lib").first_child());
    for (pugi::xml_node c = doc.child("render_lib").first_child().next_sibling(); c; c = c.next_sibling())
      m.render += nodeXml(c);
    run.render(m.xml(), s.where(), false);
    expected = 1;
  } else {
    ADD_FAILURE() << s.where() << ": an XML block of the docs must be a scene or a <material>, <texture>, <light>, "
                  << "<integrator>, <render_settings> or <render_lib> fragment (got <" << kind
                  << ">); write other examples as ```text";
  }
  return expected;
}

}  // namespace

TEST(DocsSnippets, EveryXmlBlockOfTheDocsRenders) {
  const std::vector<Snippet> all = xmlSnippets();
  ASSERT_FALSE(all.empty());
  int n = 0, classified = 0;
  for (const Snippet& s : all) {
    SCOPED_TRACE(s.where());
    int renders = 0;
    const int expected = renderSnippet(s, n++, renders);
    if (expected > 0) ++classified;
    else ADD_FAILURE() << s.where() << ": the block was not rendered";
    EXPECT_EQ(renders, expected) << s.where() << ": rendered " << renders << " times, its kind asks for " << expected;
  }
  EXPECT_EQ(classified, int(all.size())) << "of " << all.size() << " xml blocks, " << classified << " were classified and rendered";
}
