// Helpers for the tests that hold the documentation to the code (test_docs_snippets.cpp,
// test_documented_parameters.cpp): reading the docs, a minimal scene around a fragment, rendering
// a scene folder on disk.
#pragma once
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scene_io/hydra/hydra_loader.h"
#include "hydra_core/render/integrator.h"
#include "hydra_core/render/scene.h"

namespace hf::test {

namespace fs = std::filesystem;

inline std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// README.md and docs/*.md, relative names ("docs/cli.md").
inline std::vector<std::string> documentationFiles() {
  std::vector<std::string> files = {"README.md"};
  std::vector<std::string> docs;
  for (auto& e : fs::directory_iterator(fs::path(HF_SOURCE_DIR) / "docs"))
    if (e.path().extension() == ".md") docs.push_back("docs/" + e.path().filename().string());
  std::sort(docs.begin(), docs.end());
  files.insert(files.end(), docs.begin(), docs.end());
  return files;
}

struct Snippet {
  std::string file;  // "docs/materials.md"
  int line = 0;      // of the opening ```xml
  std::string xml;
  std::string where() const { return file + ":" + std::to_string(line); }
};

// The ```xml blocks of one text (file names the snippets). A fence is a line that starts, after
// indentation, with ```; its info string (the rest of the line, trimmed, any case) "xml" opens an
// xml block. A fence that is never closed is reported in `problems` ("file:line: ...").
inline std::vector<Snippet> xmlSnippetsOf(const std::string& text, const std::string& file, std::vector<std::string>* problems) {
  std::vector<Snippet> out;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0, openLine = 0;
  bool inFence = false, isXml = false;
  std::string body;
  auto trim = [](std::string s) {
    s.erase(0, s.find_first_not_of(" \t\r"));
    s.erase(s.find_last_not_of(" \t\r") + 1);
    return s;
  };
  while (std::getline(in, line)) {
    ++lineNo;
    const std::string t = trim(line);
    if (t.rfind("```", 0) == 0) {
      if (!inFence) {
        std::string info = trim(t.substr(3));
        std::transform(info.begin(), info.end(), info.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        inFence = true;
        isXml = info == "xml";
        openLine = lineNo;
        body.clear();
      } else if (t == "```") {
        if (isXml) out.push_back(Snippet{file, openLine, body});
        inFence = false;
      } else if (isXml) {  // "```text" inside an xml block: not closed where it looks closed
        if (problems) problems->push_back(file + ":" + std::to_string(lineNo) + ": a fence inside the xml block of line " +
                                          std::to_string(openLine));
      }
      continue;
    }
    if (inFence) body += line + "\n";
  }
  if (inFence && problems)
    problems->push_back(file + ":" + std::to_string(openLine) + ": a ``` block that is never closed");
  return out;
}

// Every ```xml block of the documentation (README.md and docs/*.md).
inline std::vector<Snippet> xmlSnippets(std::vector<std::string>* problems = nullptr) {
  std::vector<Snippet> out;
  for (const auto& f : documentationFiles()) {
    auto s = xmlSnippetsOf(readText(fs::path(HF_SOURCE_DIR) / f), f, problems);
    out.insert(out.end(), s.begin(), s.end());
  }
  return out;
}

// A 4x4 RGB PNG and a 3-band spectral EXR (S0.400nm, S0.550nm, S0.700nm), for textures a scene
// refers to.
inline void writeSmallPng(const fs::path& p) {
  auto out = OIIO::ImageOutput::create(p.string());
  OIIO::ImageSpec spec(4, 4, 3, OIIO::TypeDesc::UINT8);
  std::vector<unsigned char> px(48);
  for (size_t i = 0; i < px.size(); ++i) px[i] = (unsigned char)(40 + 13 * i);
  out->open(p.string(), spec);
  out->write_image(OIIO::TypeDesc::UINT8, px.data());
  out->close();
}
inline void writeSpectralExr(const fs::path& p) {
  auto out = OIIO::ImageOutput::create(p.string());
  OIIO::ImageSpec spec(4, 4, 3, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"S0.400nm", "S0.550nm", "S0.700nm"};
  std::vector<float> px(48);
  for (size_t i = 0; i < px.size(); ++i) px[i] = 0.1f + 0.015f * float(i);
  out->open(p.string(), spec);
  out->write_image(OIIO::TypeDesc::FLOAT, px.data());
  out->close();
}

// The pieces of a minimal scene: a diffuse sphere (r = 1) at the origin under a sky and a point
// light, a camera at distance 4. Fragments replace or extend each library.
struct MiniScene {
  std::string textures, spectra, materials = R"(<material id="0" name="white" type="diffuse"><reflectance val="0.6"/></material>)";
  std::string lights = R"(<light id="0" name="sky" type="sky" shape="point" distribution="uniform"><intensity><color val="0.5 0.5 0.5"/><multiplier val="1"/></intensity></light>
<light id="1" name="lamp" type="point" shape="point" distribution="uniform"><intensity><color val="1 1 1"/><multiplier val="20"/></intensity></light>)";
  std::string lightInstances = R"(<instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/>
<instance_light id="1" light_id="1" matrix="1 0 0 2 0 1 0 3 0 0 1 3 0 0 0 1"/>)";
  int sphereMaterial = 0;  // materials_lib id on the sphere (through a remap list)
  std::string render = R"(<render_settings type="HydraModern" id="0"><width>8</width><height>8</height><trace_depth>4</trace_depth><diff_trace_depth>4</diff_trace_depth><maxRaysPerPixel>2</maxRaysPerPixel></render_settings>)";
  std::string extraInstances;

  std::string xml() const {
    const std::string sphere = std::string(HF_SOURCE_DIR) + "/scenes/fourier/meshes/sphere_r1.vsgf";
    return "<textures_lib>" + textures + "</textures_lib>\n<spectra_lib>" + spectra + "</spectra_lib>\n<materials_lib>" +
           materials + "</materials_lib>\n<geometry_lib><mesh id=\"0\" name=\"sphere\" type=\"vsgf\" loc=\"" + sphere +
           "\"/></geometry_lib>\n<lights_lib>" + lights + "</lights_lib>\n" +
           R"(<cam_lib><camera id="0" name="c" type="uvn"><fov>40</fov><position>0 0.5 4</position><look_at>0 0 0</look_at><up>0 1 0</up></camera></cam_lib>
<render_lib>)" + render + "</render_lib>\n<scenes><scene id=\"0\" name=\"s\"><remap_lists><remap_list id=\"0\" size=\"2\" val=\"0 " +
           std::to_string(sphereMaterial) + "\"/></remap_lists>\n<instance id=\"0\" mesh_id=\"0\" rmap_id=\"0\" matrix=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\"/>\n" +
           extraInstances + lightInstances + "</scene></scenes>\n";
  }
};

struct Rendered {
  Image image;
  std::string description;
  std::vector<std::string> extraOutputs;
};

// Loads dir/scene.xml from disk, builds the integrator (the scene's, or `integrator` if given)
// with extra parameters, renders w x h at spp, seed 3. Throws hf::Error on any problem.
inline Rendered renderSceneFile(const fs::path& scene, const std::string& integrator = "",
                                const std::map<std::string, std::string>& params = {}, int w = 8, int h = 8, int spp = 2) {
  auto s = loadHydraScene(scene.string());
  std::string type = integrator.empty() ? s->integrator.type : integrator;
  ParamSet ps = integrator.empty() ? s->integrator.params : ParamSet();
  for (const auto& [k, v] : params) ps.set(k, v, SourceLoc{"test", 0});
  auto in = IntegratorRegistry::instance().create("integrator", type, s->integrator.loc, ps);
  ps.checkUnused("integrator '" + type + "'");
  RenderOptions opt;
  opt.width = w;
  opt.height = h;
  opt.spp = spp;
  opt.seed = 3;
  in->prepare(*s, opt);
  in->render(*s, opt);
  Rendered r;
  r.image = in->film().image();
  r.description = in->describe();
  for (const auto& [p, img] : in->film().extraOutputs((scene.parent_path() / "out.exr").string(), ExtraOutputOptions{})) r.extraOutputs.push_back(p);
  return r;
}

}  // namespace hf::test
