// Hydra XML loader: every error case with its file:line, and every attribute, element and setting
// that nothing reads reported with the nearest known name (an error under --strict).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <tuple>

#include "loader_test_scene.h"
#include "scene_io/hydra/hydra_loader.h"
#include "test_loader_util.h"

namespace hf {
namespace {

struct ErrorCase {
  std::string what;       // expected substring
  std::string lineMark;   // text on the line the error must name ("" = no line check)
};

void expectError(test::Vfs& vfs, const std::string& xml, const ErrorCase& c) {
  std::string e = vfs.error(xml);
  ASSERT_FALSE(e.empty()) << "expected an error containing '" << c.what << "'";
  EXPECT_NE(e.find(c.what), std::string::npos) << e;
  if (!c.lineMark.empty()) {
    EXPECT_EQ(e.rfind("vfs/scene.xml:" + std::to_string(lineOf(xml, c.lineMark)) + ": ", 0), 0u) << e;
  }
}

TEST_F(LoaderTest, MalformedXmlLineNumber) {
  std::string xml = SceneText().str();
  size_t p = xml.find("<cam_lib>");
  xml.insert(p, "<broken attr=\"1\">\n</notbroken>\n");
  std::string e = vfs.error(xml);
  EXPECT_NE(e.find("malformed XML"), std::string::npos) << e;
  EXPECT_EQ(e.rfind("vfs/scene.xml:" + std::to_string(lineOf(xml, "</notbroken>")) + ":", 0), 0u) << e;
}

// One library of the minimal scene replaced by a broken one, and the error it must give.
struct BrokenLibrary {
  std::string SceneText::*library;
  std::string text;
  ErrorCase error;
};
void expectErrors(test::Vfs& vfs, const std::vector<BrokenLibrary>& cases) {
  for (const BrokenLibrary& c : cases) {
    SCOPED_TRACE(c.error.what);
    SceneText t;
    t.*c.library = c.text;
    expectError(vfs, t.str(), c.error);
  }
}
// materials_lib with the one material m0 of type loader_test_mat whose children are `body` (on
// the next line).
std::string materialM0(const std::string& body) {
  return "<materials_lib><material id=\"0\" name=\"m0\" type=\"loader_test_mat\">\n      " + body +
         "</material></materials_lib>";
}
// scenes with one scene whose children are `body` (on the next line).
std::string sceneWith(const std::string& body) { return "<scenes><scene id=\"0\">\n      " + body + "</scene></scenes>"; }

TEST_F(LoaderTest, DanglingIds) {
  expectErrors(vfs, {
      {&SceneText::scenes, sceneWith(R"(<instance id="0" mesh_id="3" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)"),
       {"mesh_id 3 is not in geometry_lib", "mesh_id=\"3\""}},
      {&SceneText::scenes,
       sceneWith(R"(<instance id="0" mesh_id="0" rmap_id="2" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)"),
       {"rmap_id 2 is not in remap_lists", "rmap_id=\"2\""}},
  });
  {
    vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh(0, 6));
    SceneText t;
    expectError(vfs, t.str(), {"uses material id 6 which is not in materials_lib", "mesh_id=\"0\""});
    vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh());
  }
  expectErrors(vfs, {
      {&SceneText::materials, materialM0(R"(<reflectance val="1"><spectrum id="9" type="ref"/></reflectance>)"),
       {"spectrum id 9 is not in spectra_lib", "<spectrum id=\"9\""}},
      {&SceneText::materials, materialM0(R"(<reflectance val="1"><texture id="4" type="texref"/></reflectance>)"),
       {"texture id 4 is not in textures_lib", "<texture id=\"4\""}},
      {&SceneText::materials, materialM0(R"(<ref id="5"/>)"),
       {"material id 5 is not in materials_lib", "<ref id=\"5\""}},
      {&SceneText::scenes, sceneWith(R"(<instance_light id="0" light_id="4" matrix="1 0 0 0 0 1 0 3 0 0 1 0 0 0 0 1"/>)"),
       {"light_id 4 is not in lights_lib", "light_id=\"4\""}},
      {&SceneText::scenes,
       sceneWith(R"(<instance id="0" mesh_id="0" light_id="2" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)"),
       {"light_id 2 is not in lights_lib", "light_id=\"2\""}},
      {&SceneText::scenes, R"(<scenes><scene id="0"><remap_lists>
      <remap_list id="0" size="2" val="0 77"/></remap_lists></scene></scenes>)",
       {"maps to material id 77", "val=\"0 77\""}},
  });
}

TEST_F(LoaderTest, MissingFiles) {
  expectErrors(vfs, {
      {&SceneText::geometry, R"(<geometry_lib>
      <mesh id="0" name="quad" type="vsgf" loc="nope.vsgf"/></geometry_lib>)",
       {"nope.vsgf' not found", "nope.vsgf"}},
      {&SceneText::spectra, R"(<spectra_lib>
      <spectrum id="0" name="x" loc="spd/missing.spd"/></spectra_lib>)",
       {"missing.spd' not found", "missing.spd"}},
  });
  {
    SceneText t;
    t.textures = R"(<textures_lib>
      <texture id="0" name="x" loc="missing.image4ub" offset="8"/></textures_lib>)";
    EXPECT_EQ(vfs.error(t.str()), "");  // unused: never read
    t.materials = materialM0(R"(<reflectance val="1"><texture id="0" type="texref"/></reflectance>)");
    expectError(vfs, t.str(), {"missing.image4ub' not found", "missing.image4ub"});
  }
  EXPECT_THROW(loadHydraScene("/definitely/not/here.xml", {}), Error);
}

TEST_F(LoaderTest, BadNumbers) {
  expectErrors(vfs, {
      {&SceneText::materials, materialM0(R"(<alpha val="0.x5"/>)"), {"bad number '0.x5'", "0.x5"}},
      {&SceneText::scenes, sceneWith(R"(<instance id="0" mesh_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0"/>)"),
       {"must have 16 numbers", "<instance"}},
      {&SceneText::render, R"(<render_lib><render_settings id="0">
      <width>6x4</width></render_settings></render_lib>)",
       {"bad integer '6x4'", "<width>"}},
      {&SceneText::materials, materialM0(R"(<alpha val="1e60"/>)"), {"out of the float range", "1e60"}},
  });
  for (const char* v : {"1e-60", "1.5e-42", "3.0e38", "-2.5E+37", "+0.5", ".25"}) {  // tiny and huge are fine
    SceneText t;
    t.materials = std::string(R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><alpha val=")") + v +
                  R"("/></material></materials_lib>)";
    EXPECT_EQ(vfs.error(t.str()), "") << v;
  }
}

TEST_F(LoaderTest, UnknownMaterialParameter) {
  SceneText t;
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat">
      <reflectance val="0.5"/>
      <alpah val="0.2"/></material></materials_lib>)";
  std::string xml = t.str();
  expectError(vfs, xml, {"unknown parameter 'alpah' in material 'm0' (type 'loader_test_mat')", "<alpah"});
  std::string e = vfs.error(xml);
  EXPECT_NE(e.find("alpha"), std::string::npos) << e;  // names what it reads
  // An unread child of a read element is unknown too.
  SceneText t2;
  t2.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5">
      <spektrum id="0" type="ref"/></reflectance></material></materials_lib>)";
  expectError(vfs, t2.str(), {"unknown parameter 'reflectance/spektrum'", "<spektrum"});
}

TEST_F(LoaderTest, UnknownMaterialTypeNamesTheRegisteredOnes) {
  SceneText t;
  t.materials = R"(<materials_lib>
      <material id="0" name="m0" type="velvet"/></materials_lib>)";
  std::string xml = t.str();
  expectError(vfs, xml, {"unsupported material type 'velvet'", "type=\"velvet\""});
  std::string e = vfs.error(xml);
  EXPECT_NE(e.find("loader_test_mat"), std::string::npos) << e;
}

TEST_F(LoaderTest, UnknownLightParameterAndType) {
  {
    SceneText t;
    t.lights = R"(<lights_lib><light id="0" name="l" type="point" distribution="uniform">
      <intensity><color val="1"/><multiplier val="1"/></intensity>
      <falloff val="3"/></light></lights_lib>)";
    expectError(vfs, t.str(), {"unknown parameter 'falloff' in light 'l' (type 'point')", "<falloff"});
  }
  {
    SceneText t;
    t.lights = R"(<lights_lib>
      <light id="0" name="l" type="laser"/></lights_lib>)";
    std::string xml = t.str();
    expectError(vfs, xml, {"unsupported light type 'laser'", "type=\"laser\""});
    EXPECT_NE(vfs.error(xml).find("area"), std::string::npos);
  }
}

TEST_F(LoaderTest, UnknownAttributeOfAnAttributeStyleElement) {
  SceneText t;
  t.lights = R"(<lights_lib><light id="0" name="a" type="area" shape="rect">
      <size half_lenght="1" half_width="1"/><intensity><color val="1"/><multiplier val="1"/></intensity></light></lights_lib>)";
  expectError(vfs, t.str(), {"unknown attribute 'half_lenght' of <size> in light 'a' (type 'area')", "half_lenght"});
}

TEST_F(LoaderTest, DuplicateIds) {
  SceneText t;
  t.materials = R"(<materials_lib><material id="0" name="a" type="loader_test_mat"/>
      <material id="0" name="b" type="loader_test_mat"/></materials_lib>)";
  expectError(vfs, t.str(), {"duplicate material id 0", "name=\"b\""});
}

// ---------------------------------------------------------------------------------------------
// Leniency: unused library entries are skipped; recognised-but-unimplemented features warn
// (errors under strict); malformed input stays an error.

// A procedural texture entry as the 3ds Max exporter writes one (the .c file is never read).
std::string procTexture(int id, const std::string& cfile) {
  return "<texture id=\"" + std::to_string(id) + "\" name=\"p\" type=\"proc\">\n"
         "  <code file=\"c:/[Hydra]/pluginFiles/ProceduralTextures/" + cfile + "\" main=\"main\" loc=\"data/proctex_0000" +
         std::to_string(id) + ".c\">\n"
         "    <generated><arg id=\"0\" type=\"float\" name=\"x\" size=\"1\" wsize=\"1\" woffset=\"0\"/><return type=\"float4\"/>"
         "</generated>\n  </code>\n</texture>\n";
}

TEST_F(LoaderTest, UnusedLibraryEntriesAreSkippedWithoutWarnings) {
  SceneText t;
  t.textures = "<textures_lib>\n" + procTexture(1, "falloff.c") + procTexture(2, "some_unknown_noise.c") +
               R"(<texture id="3" name="gone" loc="data/not_there.image4ub" offset="8"/></textures_lib>)";
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5"/></material>
      <material id="5" name="unused" type="hydra_material"><reflectivity><no_such_thing val="1"/></reflectivity>
        <diffuse><color val="1 1 1"><texture id="2" type="texref_proc"/></color></diffuse></material>
      <material id="6" name="unused2" type="a_type_nobody_registered"/></materials_lib>)";
  auto s = vfs.load(t.str());
  EXPECT_TRUE(s->warnings.empty()) << s->warnings.front().str();
  ASSERT_EQ(s->materials.size(), 1u);
  EXPECT_EQ(s->materialNames, (std::vector<std::string>{"m0"}));
  EXPECT_EQ(s->materialIndexById.count(5), 0u);
  EXPECT_TRUE(s->textures.empty());
  // Strict changes nothing for unused entries.
  LoadOptions strict = vfs.options();
  strict.strict = true;
  EXPECT_NO_THROW(loadHydraScene("vfs/scene.xml", strict));
}

TEST_F(LoaderTest, UsedUnsupportedProceduralTextureWarnsOnceAndFailsUnderStrict) {
  SceneText t;
  t.textures = "<textures_lib>\n" + procTexture(2, "some_unknown_noise.c") + "</textures_lib>";
  vfs.files["vfs/quad.vsgf"] = writeVsgf(test::quadMesh(0, 1));
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5 0.5 0.5">
        <texture id="2" type="texref_proc"><arg id="0" name="x" type="float" size="1" val="1"/></texture>
      </reflectance></material>
      <material id="1" name="m1" type="loader_test_mat"><reflectance val="0.5">
        <texture id="2" type="texref_proc"><arg id="0" name="x" type="float" size="1" val="2"/></texture>
      </reflectance></material></materials_lib>)";
  const std::string xml = t.str();
  auto s = vfs.load(xml);
  ASSERT_EQ(s->warnings.size(), 2u);  // two references, one kind: summarised as one line
  const Warning& w = s->warnings[0];
  EXPECT_EQ(w.loc.file, "vfs/scene.xml");
  EXPECT_EQ(w.loc.line, lineOf(xml, "<texture id=\"2\" type=\"texref_proc\">"));
  EXPECT_NE(w.message.find("some_unknown_noise.c"), std::string::npos) << w.message;
  EXPECT_NE(w.message.find("untextured"), std::string::npos) << w.message;  // what is done instead
  auto lines = summarizeWarnings(s->warnings);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("vfs/scene.xml:" + std::to_string(w.loc.line) + ": warning: ", 0), 0u) << lines[0];
  // The parameter keeps its own value (no texture).
  auto* m = dynamic_cast<const LoaderTestMaterial*>(s->materials[0].get());
  ASSERT_TRUE(m);
  EXPECT_FALSE(m->refl.hasTexture());
  // --strict: the same text as an error.
  LoadOptions strict = vfs.options();
  strict.strict = true;
  try {
    loadHydraScene("vfs/scene.xml", strict);
    FAIL() << "no error under strict";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("vfs/scene.xml:" + std::to_string(w.loc.line) + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find("some_unknown_noise.c"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--strict"), std::string::npos) << msg;
  }
}

// A render setting nobody reads is a located warning naming it and the nearest known one (an
// error under --strict); HydraCore2/3's own settings are read and ignored without a word.
TEST_F(LoaderTest, UnknownRenderSettingWarnsWithTheNearestName) {
  SceneText t;
  t.render = R"(<render_lib><render_settings type="HydraModern" id="0"><width>64</width><height>32</height>
      <maxRaysPerPixel>4</maxRaysPerPixel><method_primary>pathtracing</method_primary><pt_error>2</pt_error>
      <maxRaysPerPixels>1024</maxRaysPerPixels></render_settings></render_lib>)";
  const std::string xml = t.str();
  auto s = vfs.load(xml);
  ASSERT_EQ(s->warnings.size(), 1u);
  EXPECT_EQ(s->warnings[0].loc.line, lineOf(xml, "<maxRaysPerPixels>"));
  EXPECT_NE(s->warnings[0].message.find("<maxRaysPerPixels> is not known"), std::string::npos) << s->warnings[0].message;
  EXPECT_NE(s->warnings[0].message.find("did you mean <maxRaysPerPixel>?"), std::string::npos) << s->warnings[0].message;
  EXPECT_EQ(s->settings.spp, 4);
  LoadOptions strict = vfs.options();
  strict.strict = true;
  EXPECT_THROW(loadHydraScene("vfs/scene.xml", strict), Error);
}

// Attribute typos never pass silently: an attribute nothing reads is a located warning with the
// nearest name (an error under --strict); a value or a required attribute that is absent while a
// near miss is present is an error naming both.
TEST_F(LoaderTest, MisspelledAttributesWarnOrFailWithTheNearestName) {
  auto warningsOf = [&](const SceneText& t) {
    auto s = vfs.load(t.str());
    std::string all;
    for (const Warning& w : s->warnings) all += w.str() + "\n";
    return all;
  };
  {  // a stray attribute beside the value
    SceneText t;
    t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5" vla="0.9"/></material></materials_lib>)";
    const std::string w = warningsOf(t);
    EXPECT_NE(w.find("attribute 'vla' of <reflectance> in material 'm0'"), std::string::npos) << w;
    EXPECT_NE(w.find("did you mean 'val'?"), std::string::npos) << w;
    LoadOptions strict = vfs.options();
    strict.strict = true;
    EXPECT_THROW(loadHydraScene("vfs/scene.xml", strict), Error);
  }
  {  // the value itself misspelt: no value at all, an error
    SceneText t;
    t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance vall="0.9"/></material></materials_lib>)";
    expectError(vfs, t.str(), {"'reflectance' has no value: attribute 'vall' is not read (did you mean 'val'?)", "<reflectance vall"});
  }
  {  // a light's and a material's own attributes
    SceneText t;
    t.lights = R"(<lights_lib><light id="0" name="l" type="point" shape="point" distribution="uniform" visibel="0">
      <intensity><color val="1 1 1"/><multiplier val="2"/></intensity></light></lights_lib>)";
    const std::string w = warningsOf(t);
    EXPECT_NE(w.find("attribute 'visibel' of <light> in light 'l'"), std::string::npos) << w;
    EXPECT_NE(w.find("did you mean 'visible'?"), std::string::npos) << w;
  }
  {  // instance attributes: required ones with a near miss are errors, strays are warnings
    const std::string good = R"(<instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)";
    for (const auto& [from, to, what] : std::vector<std::tuple<std::string, std::string, std::string>>{
             {"rmap_id=", "rmap_idd=", "<instance> has no attribute 'rmap_id' but an unknown 'rmap_idd' (did you mean 'rmap_id'?)"},
             {"matrix=", "matrx=", "<instance> has no attribute 'matrix' but an unknown 'matrx' (did you mean 'matrix'?)"},
             {"mesh_id=", "mesh_idd=", "<instance> has no attribute 'mesh_id' but an unknown 'mesh_idd'"}}) {
      SceneText t;
      std::string inst = good;
      inst.replace(inst.find(from), from.size(), to);
      t.scenes.replace(t.scenes.find(good), good.size(), inst);
      expectError(vfs, t.str(), {what, "<instance id=\"0\""});
    }
    SceneText t;
    t.scenes.replace(t.scenes.find(good), good.size(),
                     R"(<instance id="0" mesh_id="0" rmap_id="-1" scn_idd="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>)");
    const std::string w = warningsOf(t);
    EXPECT_NE(w.find("attribute 'scn_idd' of <instance> is not read; it is ignored (did you mean 'scn_id'?)"), std::string::npos) << w;
  }
  {  // library entries: a mesh's loc and a spectrum's value
    SceneText t;
    t.geometry = R"(<geometry_lib><mesh id="0" name="quad" type="vsgf" locc="quad.vsgf"/></geometry_lib>)";
    expectError(vfs, t.str(), {"<mesh> has no attribute 'loc' but an unknown 'locc' (did you mean 'loc'?)", "<mesh id"});
    SceneText u;
    u.spectra = R"(<spectra_lib><spectrum id="0" name="flat" vaule="400 0.5 700 0.5"/></spectra_lib>)";
    expectError(vfs, u.str(), {"<spectrum> has no attribute 'value' but an unknown 'vaule' (did you mean 'value'?)", "<spectrum id"});
  }
}

TEST_F(LoaderTest, MisspelledParameterOfAUsedMaterialIsStillAnError) {
  SceneText t;
  t.textures = "<textures_lib>\n" + procTexture(1, "falloff.c") + "</textures_lib>";
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat">
      <reflectanse val="0.5"/></material></materials_lib>)";
  expectError(vfs, t.str(), {"unknown parameter 'reflectanse' in material 'm0'", "<reflectanse"});
  // A dangling texture id stays an error, also for a procedural reference.
  t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5">
      <texture id="9" type="texref_proc"/></reflectance></material></materials_lib>)";
  expectError(vfs, t.str(), {"texture id 9 is not in textures_lib", "<texture id=\"9\""});
}

TEST_F(LoaderTest, TexrefAttributesAreChecked) {
  vfs.files["vfs/tex/t.image4ub"] = std::string(8 + 4, '\0').replace(0, 8, std::string("\1\0\0\0\1\0\0\0", 8));
  auto scene = [](const std::string& attrs) {
    SceneText t;
    t.textures = R"(<textures_lib><texture id="3" name="t" loc="tex/t.image4ub" offset="8" width="1" height="1"/></textures_lib>)";
    t.materials = R"(<materials_lib><material id="0" name="m0" type="loader_test_mat"><reflectance val="0.5 0.5 0.5">
      <texture id="3" type="texref" )" + attrs + R"(/></reflectance></material></materials_lib>)";
    return t.str();
  };
  EXPECT_NO_THROW(vfs.load(scene(R"(addressing_mode_u="clamp")")));
  expectError(vfs, scene(R"(addressing_mod_u="clamp")"), {"unknown attribute 'addressing_mod_u'", "addressing_mod_u"});
  EXPECT_NE(vfs.error(scene(R"(addressing_mod_u="clamp")")).find("addressing_mode_u"), std::string::npos);
  expectError(vfs, scene(R"(input_alpha="blue")"), {"input_alpha must be alpha, rgb or luminance", "input_alpha"});
  // filter (the 3ds Max exporter writes filter="point"): nearest texel; a bad value is an error
  EXPECT_NO_THROW(vfs.load(scene(R"(filter="point")")));
  EXPECT_NO_THROW(vfs.load(scene(R"(filter="bilinear")")));
  expectError(vfs, scene(R"(filter="pointy")"), {"filter must be point, nearest, bilinear or linear", "pointy"});
}

// filter="point": the texel containing uv (no blend with its neighbours); bilinear otherwise.
}  // namespace
}  // namespace hf
