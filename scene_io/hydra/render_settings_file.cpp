// -settings FILE: see render_settings_file.h.
#include "scene_io/hydra/render_settings_file.h"

#include <fstream>
#include <sstream>

#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/scene_builder.h"

namespace hf {

std::vector<Warning> applyRenderSettingsFile(const std::string& path, RenderSettings& s, IntegratorSpec& spec,
                                             bool strict) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("cannot open settings file '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  ParamNode root = parseHydraXml(ss.str(), path);
  linkParents(root);
  const ParamNode* rs = root.child("render_settings");
  if (!rs)
    if (const ParamNode* lib = root.child("render_lib")) rs = lib->child("render_settings");
  if (!rs) fail(SourceLoc{path, 0}, "no <render_settings> element (at the top or inside <render_lib>)");
  return applyRenderSettings(*rs, path, s, spec, strict);
}

}  // namespace hf
