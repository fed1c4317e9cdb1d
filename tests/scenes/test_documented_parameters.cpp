// Every documented integrator and material parameter is honoured: giving it another value changes
// what is rendered (the image, the integrator's description or its extra outputs), or — where the
// docs say it has no effect — nothing; and its documented out-of-range values are rejected. The
// tables below are checked against the documentation (the parameter tables of docs/integrators.md
// and docs/materials.md) and against what the code reads, so that neither can drift: a parameter
// documented but not in a table, in a table but not documented, or read by the code but in no
// table, fails; so does a registered integrator or material type without cases or docs. What the
// code reads comes from the readers themselves: ParamSet::queried() for an integrator built from an
// empty parameter set, LoadOptions::materialReads for a material.
#include <gtest/gtest.h>
#include <unistd.h>

#include "tests/integrators/render_util.h"
#include "tests/scenes/docs_util.h"

using namespace hf;
using namespace hf::test;

namespace {

enum class Expect { Changes, NoEffect };

// ------------------------------------------------------------------------------------------------
// Integrators

struct IntegratorCase {
  std::vector<std::string> integrators;  // the ones it applies to
  std::string param;
  std::map<std::string, std::string> a, b;  // two settings (a: the default unless given)
  std::vector<std::map<std::string, std::string>> bad;
  Expect expect = Expect::Changes;
};

// Every path integrator reads the common parameters.
const std::vector<std::string> kAll = {"rgb", "spectral", "spec32", "fourier", "spectral_cv"};
const std::vector<std::string> kCV = {"spectral_cv"};
const std::map<std::string, std::string> kTile = {{"alpha_estimate", "tile"}};
std::map<std::string, std::string> with(std::map<std::string, std::string> m, const std::string& k, const std::string& v) {
  m[k] = v;
  return m;
}

const std::vector<IntegratorCase>& integratorCases() {
  static const std::vector<IntegratorCase> cases = {
      {kAll, "mode", {}, {{"mode", "naivept"}}, {{{"mode", "bad"}}}},
      {kAll, "max_depth", {}, {{"max_depth", "1"}}, {{{"max_depth", "-1"}}, {{"max_depth", "x"}}}},
      {kAll, "max_diffuse_depth", {}, {{"max_diffuse_depth", "0"}}, {{{"max_diffuse_depth", "-3"}}}},
      {{"spectral", "spec32"}, "wavelengths", {}, {{"wavelengths", "visible"}}, {{{"wavelengths", "foo"}}}},
      {{"fourier"}, "coefficients", {}, {{"coefficients", "4"}},
       {{{"coefficients", "65"}}, {{"coefficients", "-1"}}, {{"coefficients", "1.5"}}}},
      {{"fourier"}, "target_de", {}, {{"target_de", "40"}}, {{{"target_de", "0"}}, {{"target_de", "-1"}}, {{"target_de", "nan"}}}},
      {{"fourier"}, "max_coefficients", {}, {{"max_coefficients", "3"}},
       {{{"max_coefficients", "1"}}, {{"max_coefficients", "65"}}}},
      {{"fourier"}, "color", {}, {{"color", "mese"}}, {{{"color", "foo"}}}},
      {{"fourier"}, "framebuffer", {}, {{"framebuffer", "rgb"}}, {{{"framebuffer", "foo"}}}},
      {{"fourier"}, "write_coefficients", {}, {{"write_coefficients", "true"}},
       {{{"write_coefficients", "maybe"}}, {{"write_coefficients", "true"}, {"framebuffer", "rgb"}}}},
      // false computes every product as written: the image differs in its last bits only (equal to
      // rounding: tests/integrators/test_fourier_products.cpp)
      {{"fourier"}, "fold_products", {}, {{"fold_products", "false"}}, {{{"fold_products", "maybe"}}}},
      // spectral_cv (its coefficients default to 4; target_de and max_coefficients act with 0)
      {kCV, "wavelength_sampler", {}, {{"wavelength_sampler", "uniform"}}, {{{"wavelength_sampler", "foo"}}}},
      {kCV, "wavelength_count", {}, {{"wavelength_count", "4"}},
       {{{"wavelength_count", "0"}}, {{"wavelength_count", "33"}}, {{"wavelength_count", "2.5"}}}},
      {kCV, "coefficients", {}, {{"coefficients", "8"}}, {{{"coefficients", "65"}}, {{"coefficients", "-1"}}}},
      {kCV, "target_de", {{"coefficients", "0"}}, {{"coefficients", "0"}, {"target_de", "40"}},
       {{{"target_de", "0"}}, {{"target_de", "-1"}}}},
      {kCV, "max_coefficients", {{"coefficients", "0"}}, {{"coefficients", "0"}, {"max_coefficients", "3"}},
       {{{"max_coefficients", "1"}}, {{"max_coefficients", "65"}}}},
      {kCV, "cv_emission", {}, {{"cv_emission", "projected"}}, {{{"cv_emission", "foo"}}}},
      {kCV, "alpha", {}, {{"alpha", "0.5"}}, {{{"alpha", "nan"}}, {{"alpha", "x"}}}},
      {kCV, "alpha_estimate", {}, kTile, {{{"alpha_estimate", "foo"}}}},
      {kCV, "alpha_tile", kTile, with(kTile, "alpha_tile", "4"), {{{"alpha_tile", "0"}}}},
      {kCV, "alpha_min", kTile, with(kTile, "alpha_min", "0.5"), {{{"alpha_min", "3"}}}},
      {kCV, "alpha_max", kTile, with(kTile, "alpha_max", "1"), {{{"alpha_max", "-1"}}}},
  };
  return cases;
}

struct Observed {
  Image image;
  std::string description;
  std::vector<std::string> extra;
  bool operator==(const Observed& o) const {
    return image.data == o.image.data && description == o.description && extra == o.extra;
  }
};

Observed renderCornell(const std::string& integ, const std::map<std::string, std::string>& params) {
  Rendered r = renderSceneFile(fs::path(HF_SOURCE_DIR) / "scenes/cornell/cornell.xml", integ, params, 12, 12, 4);
  return {r.image, r.description, r.extraOutputs};
}

// Parameter names of the tables in each "## ..." section of a markdown file: section title ->
// names (first column, every `name` in it).
std::map<std::string, std::set<std::string>> tableParameters(const std::string& relPath) {
  std::map<std::string, std::set<std::string>> out;
  std::istringstream in(readText(fs::path(HF_SOURCE_DIR) / relPath));
  std::string line, section;
  bool inTable = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      section = line.substr(3);
      inTable = false;
      continue;
    }
    if (line.rfind("| parameter |", 0) == 0) {
      inTable = true;
      continue;
    }
    if (!inTable) continue;
    if (line.rfind("|", 0) != 0) {
      inTable = false;
      continue;
    }
    if (line.rfind("|---", 0) == 0) continue;
    std::string first = line.substr(1, line.find('|', 1) - 1);
    std::regex tick("`([^`]+)`");
    for (std::sregex_iterator it(first.begin(), first.end(), tick), end; it != end; ++it) out[section].insert((*it)[1]);
  }
  return out;
}

// The parameters the code reads: every name the integrator asked its (empty) parameter set for.
std::set<std::string> codeParameters(const std::string& integ) {
  ParamSet ps;
  auto in = IntegratorRegistry::instance().create("integrator", integ, SourceLoc{"probe", 0}, ps);
  return ps.queried();
}

}  // namespace

// The table above, the docs and the code name the same parameters for every integrator.
TEST(DocumentedParameters, IntegratorTablesMatchDocsAndCode) {
  auto docs = tableParameters("docs/integrators.md");
  ASSERT_FALSE(docs.empty()) << "docs/integrators.md has no parameter tables";
  for (const auto& integ : IntegratorRegistry::instance().names()) {
    EXPECT_NE(std::find(kAll.begin(), kAll.end(), integ), kAll.end()) << "integrator '" << integ << "' has no cases in this test";
    bool hasSection = false;
    for (const auto& [section, names] : docs) hasSection = hasSection || section.find("`" + integ + "`") != std::string::npos;
    if (integ != "rgb") {  // rgb has the common parameters only
      EXPECT_TRUE(hasSection) << "integrator '" << integ << "' has no \"## `" << integ << "`\" parameter table in docs/integrators.md";
    }
    std::set<std::string> documented, tested;
    for (const auto& [section, names] : docs)
      if (section.find("common") != std::string::npos || section.find("`" + integ + "`") != std::string::npos)
        documented.insert(names.begin(), names.end());
    for (const auto& c : integratorCases())
      if (std::find(c.integrators.begin(), c.integrators.end(), integ) != c.integrators.end()) tested.insert(c.param);
    EXPECT_EQ(documented, tested) << integ << ": docs/integrators.md vs this test's table";
    EXPECT_EQ(codeParameters(integ), tested) << integ << ": what the code reads vs this test's table";
  }
}

TEST(DocumentedParameters, EveryIntegratorParameterIsHonoured) {
  for (const auto& c : integratorCases())
    for (const auto& integ : c.integrators) {
      SCOPED_TRACE(integ + " " + c.param);
      Observed a = renderCornell(integ, c.a), b = renderCornell(integ, c.b);
      if (c.expect == Expect::Changes)
        EXPECT_FALSE(a == b) << integ << ": parameter '" << c.param << "' has no effect";
      else
        EXPECT_TRUE(a == b) << integ << ": parameter '" << c.param << "' is documented as having no effect";
      for (const auto& bad : c.bad) {
        std::string given;
        for (const auto& [k, v] : bad) given += k + "=" + v + " ";
        EXPECT_THROW(renderCornell(integ, bad), Error) << integ << ": " << given << "must be rejected";
      }
    }
}

// ------------------------------------------------------------------------------------------------
// Materials

namespace {

struct MaterialCase {
  std::string type;
  std::string path;  // what the loader reads ("bsdf@type", "reflectivity/glossiness", "layers/layer/k")
  std::string doc;   // how the docs write it (must occur in the type's section)
  std::string a, b;  // two bodies of the <material> element
  std::vector<std::string> bad;
  Expect expect = Expect::Changes;
};

const std::string kDiffuseBase = R"(<bsdf type="lambert"/><reflectance val="0.5"/>)";
const std::string kHydraBase = R"(<diffuse brdf_type="lambert"><color val="0.5 0.5 0.5"/></diffuse>)";
const std::string kCoat = R"(<reflectivity brdf_type="ggx"><color val="0.8 0.8 0.8"/><glossiness val="0.7"/></reflectivity>)";
std::string coat(const std::string& inner) { return "<reflectivity brdf_type=\"ggx\"><color val=\"0.8 0.8 0.8\"/>" + inner + "</reflectivity>"; }
const std::string kTex = R"(<texture id="0" type="texref"/>)";
const std::string kLayer = R"(<layers><layer><thickness val="300"/></layer></layers>)";

const std::vector<MaterialCase>& materialCases() {
  static const std::vector<MaterialCase> cases = {
      // diffuse, rough_conductor, hydra_material
      {"diffuse", "bsdf@type", "`bsdf type`", R"(<reflectance val="0.5"/>)", kDiffuseBase, {R"(<bsdf type="phong"/>)"}, Expect::NoEffect},
      {"diffuse", "reflectance", "`reflectance`", kDiffuseBase, R"(<reflectance val="0.2 0.5 0.8"/>)", {R"(<reflectance val="1 2"/>)"}},
      {"rough_conductor", "bsdf@type", "`bsdf type`", R"(<alpha val="0.3"/>)", R"(<bsdf type="ggx"/><alpha val="0.3"/>)",
       {R"(<bsdf type="beckmann"/>)"}, Expect::NoEffect},
      {"rough_conductor", "alpha", "`alpha`", R"(<alpha val="0.3"/>)", R"(<alpha val="0.05"/>)",
       {R"(<alpha val="0"/>)", R"(<alpha val="-0.1"/>)", R"(<alpha val="1.5"/>)"}},
      {"rough_conductor", "alpha_u", "`alpha_u`", R"(<alpha val="0.3"/>)", R"(<alpha_u val="0.05"/>)",
       {R"(<alpha_u val="0"/>)", R"(<alpha val="0.3"/><alpha_u val="0.2"/>)"}},
      {"rough_conductor", "alpha_v", "`alpha_v`", R"(<alpha_u val="0.3"/>)", R"(<alpha_u val="0.3"/><alpha_v val="0.05"/>)",
       {R"(<alpha_u val="0.3"/><alpha_v val="2"/>)"}},
      {"rough_conductor", "eta", "`eta`", R"(<alpha val="0.3"/>)", R"(<alpha val="0.3"/><eta val="0.2"/>)",
       {R"(<eta val="0"/>)", R"(<eta val="-1"/>)"}},
      {"rough_conductor", "k", "`k`", R"(<alpha val="0.3"/>)", R"(<alpha val="0.3"/><k val="3"/>)", {R"(<k val="-1"/>)"}},
      {"rough_conductor", "reflectance", "`reflectance`", R"(<alpha val="0.3"/>)", R"(<alpha val="0.3"/><reflectance val="1 0.5 0.5"/>)",
       {R"(<reflectance val="1 2"/>)"}},
      {"rough_conductor", "fresnel@type", "`fresnel type`", R"(<alpha val="0.3"/>)", R"(<alpha val="0.3"/><fresnel type="schlick"/>)",
       {R"(<fresnel type="foo"/>)"}},
      {"hydra_material", "diffuse@brdf_type", "`diffuse brdf_type`", R"(<diffuse><color val="0.5 0.5 0.5"/></diffuse>)", kHydraBase,
       {R"(<diffuse brdf_type="foo"><color val="0.5"/></diffuse>)"}, Expect::NoEffect},
      {"hydra_material", "diffuse@brdf_type", "`orennayar`", kHydraBase,
       R"(<diffuse brdf_type="orennayar"><color val="0.5 0.5 0.5"/><roughness val="0.8"/></diffuse>)",
       {R"(<diffuse brdf_type="orennayar"><color val="0.5 0.5 0.5"/><roughness val="-1"/></diffuse>)"}},
      {"hydra_material", "diffuse/color", "`diffuse/color`", kHydraBase, R"(<diffuse><color val="0.2 0.5 0.8"/></diffuse>)",
       {R"(<diffuse><color val="1 2"/></diffuse>)"}},
      {"hydra_material", "diffuse/roughness", "`diffuse/roughness`", kHydraBase,
       R"(<diffuse brdf_type="lambert"><color val="0.5 0.5 0.5"/><roughness val="0.5"/></diffuse>)", {}, Expect::NoEffect},
      {"hydra_material", "bsdf@type|reflectance", "`bsdf type` + `reflectance`", kHydraBase, R"(<bsdf type="lambert"/><reflectance val="0.5 0.5 0.5"/>)",
       {kHydraBase + R"(<reflectance val="0.5"/>)"}, Expect::NoEffect},
      {"hydra_material", "reflectivity/color", "`reflectivity/color`", kHydraBase, kHydraBase + kCoat, {}},
      {"hydra_material", "reflectivity/glossiness", "`reflectivity/glossiness`", kHydraBase + kCoat,
       kHydraBase + coat(R"(<glossiness val="0.3"/>)"),
       {kHydraBase + coat(R"(<glossiness val="-0.1"/>)")}},
      {"hydra_material", "reflectivity/energy_fix", "`reflectivity/energy_fix`", kHydraBase + coat(R"(<glossiness val="0.3"/>)"),
       kHydraBase + coat(R"(<glossiness val="0.3"/><energy_fix val="1"/>)"), {}},
      {"hydra_material", "reflectivity/glossiness/texture", "`reflectivity/glossiness`", kHydraBase + kCoat,
       kHydraBase + coat(R"(<glossiness val="0.7">)" + kTex + "</glossiness>"), {}},
      {"hydra_material",
       "diffuse/color@tex_apply_mode|emission/color@tex_apply_mode|reflectivity/color@tex_apply_mode|"
       "transparency/color@tex_apply_mode",
       "`tex_apply_mode`", R"(<diffuse brdf_type="lambert"><color val="0.2 0.5 0.8">)" + kTex + "</color></diffuse>",
       R"(<diffuse brdf_type="lambert"><color val="0.2 0.5 0.8" tex_apply_mode="replace">)" + kTex + "</color></diffuse>",
       {R"(<diffuse brdf_type="lambert"><color val="0.2 0.5 0.8" tex_apply_mode="foo">)" + kTex + "</color></diffuse>"}},
      {"hydra_material", "transparency/glossiness/texture", "`transparency/color`",
       kHydraBase + R"(<transparency><color val="0.5 0.5 0.5"/><glossiness val="0.5"/></transparency>)",
       kHydraBase + R"(<transparency><color val="0.5 0.5 0.5"/><glossiness val="0.5">)" + kTex + "</glossiness></transparency>", {}},
      {"hydra_material", "reflectivity/fresnel", "`reflectivity/fresnel`", kHydraBase + coat(R"(<glossiness val="0.7"/><fresnel val="1"/>)"),
       kHydraBase + coat(R"(<glossiness val="0.7"/><fresnel val="0"/>)"), {}},
      {"hydra_material", "reflectivity/fresnel_ior", "`reflectivity/fresnel_ior`",
       kHydraBase + coat(R"(<glossiness val="0.7"/><fresnel val="1"/>)"),
       kHydraBase + coat(R"(<glossiness val="0.7"/><fresnel val="1"/><fresnel_ior val="3"/>)"),
       {kHydraBase + coat(R"(<fresnel_ior val="0"/>)"), kHydraBase + coat(R"(<fresnel_ior val="-1"/>)")}},
      {"hydra_material", "reflectivity@brdf_type", "`reflectivity brdf_type`", kHydraBase + kCoat,
       kHydraBase + R"(<reflectivity brdf_type="phong"><color val="0.8 0.8 0.8"/><glossiness val="0.7"/></reflectivity>)",
       {kHydraBase + R"(<reflectivity brdf_type="foo"><color val="0.8"/></reflectivity>)"}},
      {"hydra_material", "reflectivity/extrusion|reflectivity/extrusion@val", "`reflectivity/extrusion`", kHydraBase + kCoat,
       kHydraBase + coat(R"(<glossiness val="0.7"/><extrusion val="maxcolor"/>)"),
       {kHydraBase + coat(R"(<glossiness val="0.7"/><extrusion val="foo"/>)")}, Expect::NoEffect},
      {"hydra_material", "reflectivity/extrusion", "`luminance`",
       kHydraBase + R"(<reflectivity brdf_type="ggx"><color val="0.9 0.2 0.1"/><glossiness val="0.7"/></reflectivity>)",
       kHydraBase + R"(<reflectivity brdf_type="ggx"><color val="0.9 0.2 0.1"/><glossiness val="0.7"/><extrusion val="luminance"/></reflectivity>)",
       {}},
      {"hydra_material",
       "transparency/color|transparency@brdf_type|transparency/glossiness|transparency/ior|transparency/thin_walled|"
       "transparency/fog_color|transparency/fog_multiplier",
       "`transparency/color`", kHydraBase,
       kHydraBase + R"(<transparency><color val="0.5 0.5 0.5"/><glossiness val="1"/><ior val="1.5"/></transparency>)",
       {kHydraBase + R"(<transparency><color val="0.5 0.5 0.5"/><glossiness val="-1"/></transparency>)",
        kHydraBase + R"(<transparency><color val="0.5 0.5 0.5"/><ior val="-1"/></transparency>)",
        kHydraBase + R"(<transparency brdf_type="foo"><color val="0.5 0.5 0.5"/></transparency>)",
        kHydraBase + R"(<transparency><color val="0.5 0.5 0.5"/><fog_multiplier val="-1"/></transparency>)"}},
      // emission: the radiance of a light's visible mesh comes from the light; a mesh that no
      // light is tied to emits it when hit
      {"hydra_material", "emission/color", "`emission/color`", kHydraBase, kHydraBase + R"(<emission><color val="5 5 5"/></emission>)",
       {kHydraBase + R"(<emission><color val="1 2"/></emission>)"}},
      {"hydra_material", "emission/multiplier", "`emission/multiplier`", kHydraBase + R"(<emission><color val="5 5 5"/></emission>)",
       kHydraBase + R"(<emission><color val="5 5 5"/><multiplier val="2"/></emission>)",
       {kHydraBase + R"(<emission><color val="5 5 5"/><multiplier val="-1"/></emission>)"}},
      {"hydra_material", "emission/cast_gi", "`emission/cast_gi`", kHydraBase + R"(<emission><color val="5 5 5"/></emission>)",
       kHydraBase + R"(<emission><color val="5 5 5"/><cast_gi val="0"/></emission>)", {}, Expect::NoEffect},
      // (cast_gi 0 only hides the emission from paths that bounced diffusely first: the single convex
      // object here lights nothing that the camera sees; tested in tests/materials/test_legacy_scenes.cpp)
      // dielectric, plastic, blend, hydra_blend, gltf, thin_film
      {"dielectric", "int_ior", "`int_ior`", "", R"(<int_ior val="1.9"/>)", {R"(<int_ior val="0"/>)", R"(<int_ior val="-1"/>)"}},
      {"dielectric", "ext_ior", "`ext_ior`", "", R"(<ext_ior val="1.3"/>)", {R"(<ext_ior val="0"/>)"}},
      {"plastic", "reflectance", "`reflectance`", R"(<reflectance val="0.5"/>)", R"(<reflectance val="0.2 0.5 0.8"/>)",
       {R"(<reflectance val="1 2"/>)"}},
      {"plastic", "int_ior", "`int_ior`", "", R"(<int_ior val="2"/>)", {R"(<int_ior val="0"/>)"}},
      {"plastic", "ext_ior", "`ext_ior`", "", R"(<ext_ior val="1.2"/>)", {R"(<ext_ior val="-1"/>)"}},
      {"plastic", "alpha", "`alpha`", "", R"(<alpha val="0.4"/>)", {R"(<alpha val="0"/>)", R"(<alpha val="2"/>)"}},
      {"plastic", "nonlinear", "`nonlinear`", "", R"(<nonlinear val="1"/>)", {}},
      {"plastic", "fresnel@type", "`fresnel type`", "", R"(<fresnel type="schlick"/>)", {R"(<fresnel type="foo"/>)"}},
      {"plastic", "bsdf@type", "`bsdf type`", "", R"(<bsdf type="ggx"/>)", {R"(<bsdf type="lambert"/>)"}, Expect::NoEffect},
      {"blend", "weight", "`weight`", R"(<bsdf_1 id="1"/><bsdf_2 id="2"/>)", R"(<bsdf_1 id="1"/><bsdf_2 id="2"/><weight val="0.2"/>)",
       {R"(<bsdf_1 id="1"/><bsdf_2 id="2"/><weight val="1.5"/>)", R"(<bsdf_1 id="1"/><bsdf_2 id="2"/><weight val="-0.5"/>)"}},
      {"blend", "bsdf_1@id", "`bsdf_1 id`", R"(<bsdf_1 id="1"/><bsdf_2 id="2"/>)", R"(<bsdf_1 id="3"/><bsdf_2 id="2"/>)",
       {R"(<bsdf_2 id="2"/>)", R"(<bsdf_1 id="99"/><bsdf_2 id="2"/>)", R"(<bsdf_1 id="0"/><bsdf_2 id="2"/>)"}},
      {"blend", "bsdf_2@id", "`bsdf_2 id`", R"(<bsdf_1 id="1"/><bsdf_2 id="2"/>)", R"(<bsdf_1 id="1"/><bsdf_2 id="3"/>)",
       {R"(<bsdf_1 id="1"/>)"}},
      {"hydra_blend", "blend@type", "`blend type`", "", R"(<blend type="fresnel_blend"/>)", {R"(<blend type="foo"/>)"}},
      {"hydra_blend", "blend/mask", "`blend/mask`", "", R"(<blend type="mask_blend"><mask val="0.3"/></blend>)",
       {R"(<blend><mask val="1 2"/></blend>)"}},
      {"hydra_blend", "blend/fresnel_ior", "`blend/fresnel_ior`", R"(<blend type="fresnel_blend"/>)",
       R"(<blend type="fresnel_blend"><fresnel_ior val="5"/></blend>)", {R"(<blend type="fresnel_blend"><fresnel_ior val="0"/></blend>)"}},
      {"hydra_blend", "extrusion|extrusion@val", "`extrusion`", R"(<blend><mask val="0.2 0.5 0.8"/></blend>)",
       R"(<blend><mask val="0.2 0.5 0.8"/></blend><extrusion val="luminance"/>)", {R"(<extrusion val="foo"/>)"}},
      {"hydra_blend", "@node_top|@node_bottom", "`node_top`, `node_bottom`", "", R"(<!--swap-->)", {R"(<!--top=0-->)"}},
      {"gltf", "color", "`color`", "", R"(<color val="0.2 0.5 0.8"/>)", {R"(<color val="1 2"/>)"}},
      {"gltf", "metalness", "`metalness`", "", R"(<metalness val="1"/>)", {R"(<metalness val="2"/>)", R"(<metalness val="-1"/>)"}},
      {"gltf", "coat", "`coat`", "", R"(<coat val="1"/>)", {R"(<coat val="1.5"/>)"}},
      {"gltf", "glossiness", "`glossiness`", "", R"(<glossiness val="0.9"/>)",
       {R"(<glossiness val="2"/>)", R"(<glossiness val="0.5"/><roughness val="0.5"/>)"}},
      {"gltf", "roughness", "`roughness`", "", R"(<roughness val="0.1"/>)", {R"(<roughness val="1.5"/>)"}},
      {"gltf", "fresnel_ior", "`fresnel_ior`", "", R"(<fresnel_ior val="3"/>)", {R"(<fresnel_ior val="0"/>)"}},
      {"gltf", "glossiness_metalness_coat", "`glossiness_metalness_coat`", R"(<glossiness val="0.8"/><metalness val="0.5"/><coat val="0.5"/>)",
       R"(<glossiness val="0.8"/><metalness val="0.5"/><coat val="0.5"/><glossiness_metalness_coat val="1">)" + kTex +
           "</glossiness_metalness_coat>",
       {}},
      {"gltf", "metallic_roughness", "`metallic_roughness`", R"(<metalness val="1"/>)",
       R"(<metalness val="1"/><metallic_roughness>)" + kTex + "</metallic_roughness>", {}},
      {"gltf", "normal_map", "`normal_map`", "", R"(<normal_map>)" + kTex + "</normal_map>", {}},
      {"gltf", "normal_scale", "`normal_scale`", R"(<normal_map>)" + kTex + "</normal_map>",
       R"(<normal_map>)" + kTex + R"(</normal_map><normal_scale val="0.3"/>)", {}},
      {"gltf", "alpha_mode@val|alpha", "`alpha_mode`, `alpha`", "", R"(<alpha_mode val="mask"/><alpha val="0.2"/>)",
       {R"(<alpha_mode val="foo"/>)"}},
      {"gltf", "alpha_cutoff", "`alpha_cutoff`", R"(<alpha_mode val="mask"/><alpha val="0.4"/>)",
       R"(<alpha_mode val="mask"/><alpha val="0.4"/><alpha_cutoff val="0.3"/>)", {}},
      {"gltf", "transmission", "`transmission`", "", R"(<transmission val="1"/>)", {R"(<transmission val="1.5"/>)"}},
      {"thin_film", "bsdf@type", "`bsdf type`", "", R"(<bsdf type="ggx"/>)", {R"(<bsdf type="lambert"/>)"}, Expect::NoEffect},
      // exact is the default; a neural network needs its weights file (tests/materials/test_neural_fresnel.cpp)
      {"thin_film", "fresnel@type", "`fresnel type`", "", R"(<fresnel type="exact"/>)",
       {R"(<fresnel type="foo"/>)", R"(<fresnel type="neural"/>)", R"(<fresnel type="neural" loc="missing.hfnn"/>)"}, Expect::NoEffect},
      {"thin_film", "alpha", "`alpha`", "", R"(<alpha val="0.4"/>)", {R"(<alpha val="-0.1"/>)", R"(<alpha val="1.5"/>)"}},
      {"thin_film", "eta", "`eta`", "", R"(<eta val="2.5"/>)", {R"(<eta val="0"/>)"}},
      {"thin_film", "k", "`k`", "", R"(<k val="2"/>)", {R"(<k val="-1"/>)"}},
      {"thin_film", "ext_ior", "`ext_ior`", "", R"(<ext_ior val="1.3"/>)", {R"(<ext_ior val="0"/>)"}},
      {"thin_film", "transparent", "`transparent`", R"(<alpha val="0.0001"/>)", R"(<alpha val="0.0001"/><transparent val="1"/>)",
       {R"(<alpha val="0.1"/><transparent val="1"/>)"}},
      {"thin_film", "layers/layer/thickness", "`layers/layer/thickness`", kLayer, R"(<layers><layer><thickness val="500"/></layer></layers>)",
       {R"(<layers><layer><thickness val="-5"/></layer></layers>)", R"(<layers><layer/></layers>)", R"(<layers/>)"}},
      {"thin_film", "layers/layer/eta", "`layers/layer/eta`", kLayer, R"(<layers><layer><thickness val="300"/><eta val="2"/></layer></layers>)",
       {R"(<layers><layer><thickness val="300"/><eta val="0"/></layer></layers>)"}},
      {"thin_film", "layers/layer/k", "`layers/layer/k`", kLayer, R"(<layers><layer><thickness val="300"/><k val="1"/></layer></layers>)",
       {R"(<layers><layer><thickness val="300"/><k val="-1"/></layer></layers>)"}},
      {"thin_film", "thickness_map|thickness_map@min|thickness_map@max", "`thickness_map`", kLayer, kLayer + R"(<thickness_map min="100" max="600">)" + kTex + "</thickness_map>",
       {kLayer + R"(<thickness_map min="400" max="200">)" + kTex + "</thickness_map>",
        kLayer + R"(<thickness_map min="-1" max="200">)" + kTex + "</thickness_map>",
        R"(<thickness_map min="100" max="200">)" + kTex + "</thickness_map>"}},
  };
  return cases;
}

// A scene folder with the material on the sphere (and diffuse materials 1..3 for blends, a PNG
// texture id 0).
struct MaterialScene {
  fs::path dir;
  MaterialScene() {
    dir = fs::temp_directory_path() / ("hf_docparams_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    writeSmallPng(dir / "tex.png");
  }
  ~MaterialScene() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path write(const std::string& type, const std::string& body) {
    MiniScene m;
    m.textures = R"(<texture id="0" name="t" loc="tex.png"/>)";
    // hydra_blend mixes materials 1 (top) and 2 (bottom); "<!--swap-->" swaps them, "<!--top=0-->"
    // makes the blend its own child (a cycle).
    std::string attrs;
    if (type == "hydra_blend")
      attrs = body.find("<!--swap-->") != std::string::npos   ? R"( node_top="2" node_bottom="1")"
              : body.find("<!--top=0-->") != std::string::npos ? R"( node_top="0" node_bottom="1")"
                                                               : R"( node_top="1" node_bottom="2")";
    m.materials = "<material id=\"0\" name=\"m\" type=\"" + type + "\"" + attrs + ">" + body + "</material>" +
                  R"(<material id="1" name="c1" type="diffuse"><reflectance val="0.2"/></material>
<material id="2" name="c2" type="diffuse"><reflectance val="0.8 0.3 0.3"/></material>
<material id="3" name="c3" type="rough_conductor"><alpha val="0.2"/></material>)";
    std::ofstream(dir / "scene.xml") << m.xml();
    return dir / "scene.xml";
  }
  Observed render(const std::string& type, const std::string& body, const std::string& integ = "spectral") {
    Rendered r = renderSceneFile(write(type, body), integ, {}, 12, 12, 4);
    return {r.image, r.description, r.extraOutputs};
  }
};

const char* const kMaterialsDoc = "docs/materials.md";

// The text of the "## `type`" section of the materials page (up to the next "## ").
std::string materialSection(const std::string& type) {
  const std::string text = readText(fs::path(HF_SOURCE_DIR) / kMaterialsDoc);
  const std::string h = "\n## `" + type + "`";
  size_t at = text.find(h);
  if (at == std::string::npos) return "";
  size_t end = text.find("\n## ", at + h.size());
  return text.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

// What a material of this type reads for this body: the paths its plugin asked the loader for
// (LoadOptions::materialReads), with indices dropped (layers/layer[0]/k -> layers/layer/k).
std::set<std::string> materialReads(MaterialScene& s, const std::string& type, const std::string& body) {
  std::set<std::string> names;
  bool called = false;
  LoadOptions opt;
  opt.materialReads = [&](int id, const std::string& t, const std::vector<std::string>& paths) {
    if (id != 0) return;  // the children of blends
    called = true;
    EXPECT_EQ(t, type);
    for (const auto& p : paths) names.insert(std::regex_replace(p, std::regex(R"(\[[0-9]+\])"), ""));
  };
  try {
    loadHydraScene(s.write(type, body).string(), opt);
  } catch (const std::exception& e) {
    ADD_FAILURE() << type << ": a case's body does not load: " << e.what() << "\n" << body;
  }
  EXPECT_TRUE(called) << type << ": the loader reported no reads of material 0";
  return names;
}

}  // namespace

// Every case is documented in its type's section; every parameter of the type's table has a case;
// everything the code reads (for each case's bodies) has a case.
TEST(DocumentedParameters, MaterialTablesMatchDocsAndCode) {
  std::map<std::string, std::vector<const MaterialCase*>> byType;
  for (const auto& c : materialCases()) byType[c.type].push_back(&c);
  const auto tables = tableParameters(kMaterialsDoc);
  MaterialScene scene;
  for (const auto& type : MaterialRegistry::instance().names()) {
    if (!byType.count(type)) {
      ADD_FAILURE() << "material type '" << type << "' has no cases in this test";
      continue;
    }
    const std::string section = materialSection(type);
    ASSERT_FALSE(section.empty()) << "no \"## `" << type << "`\" section in " << kMaterialsDoc;
    std::set<std::string> paths;  // read paths the cases cover ("a|b": a case covers several)
    for (const MaterialCase* c : byType[type]) {
      std::istringstream ps(c->path);
      std::string p;
      while (std::getline(ps, p, '|')) paths.insert(p);
      EXPECT_NE(section.find(c->doc), std::string::npos) << type << ": '" << c->doc << "' is not in its documentation";
    }

    // The rows of the parameter table(s) of the type's section.
    std::set<std::string> documented;
    for (const auto& [title, names] : tables)
      if (title.rfind("`" + type + "`", 0) == 0) documented.insert(names.begin(), names.end());
    EXPECT_FALSE(documented.empty()) << type << ": its section has no \"| parameter |\" table";
    for (const auto& n : documented) {
      bool covered = false;
      for (const MaterialCase* c : byType[type]) covered = covered || c->doc.find("`" + n + "`") != std::string::npos;
      EXPECT_TRUE(covered) << type << ": documented parameter '" << n << "' has no case";
    }
    // What the code reads.
    for (const MaterialCase* c : byType[type])
      for (const std::string* body : {&c->a, &c->b})
        for (const auto& r : materialReads(scene, type, *body)) {
          const std::string& p = r;
          bool covered = paths.count(p) > 0;
          EXPECT_TRUE(covered) << type << " reads '" << p << "' but no case tests it";
        }
  }
}

TEST(DocumentedParameters, EveryMaterialParameterIsHonoured) {
  MaterialScene scene;
  for (const auto& c : materialCases()) {
    SCOPED_TRACE(c.type + " " + c.path);
    Observed a, b;
    try {
      a = scene.render(c.type, c.a);
      b = scene.render(c.type, c.b);
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.type << " " << c.path << ": a documented value fails: " << e.what();
      continue;
    }
    if (c.expect == Expect::Changes)
      EXPECT_FALSE(a == b) << c.type << ": parameter '" << c.path << "' has no effect";
    else
      EXPECT_TRUE(a == b) << c.type << ": parameter '" << c.path << "' is documented as having no effect";
    for (const auto& bad : c.bad) EXPECT_THROW(scene.render(c.type, bad), Error) << c.type << ": must be rejected: " << bad;
  }
}
