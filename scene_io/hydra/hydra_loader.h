// Hydra XML scene loader (HydraAPI / HydraCore3 "statex" files). See docs/scene-format.md for every
// element that is read, the units and the error messages.
//
//   hf::LoadOptions opt;
//   opt.sceneDir = "scenes/hydracore3";          // -scn_dir; empty = the scene file's folder
//   auto scene = hf::loadHydraScene("scenes/hydracore3/test_spectral/x.xml", opt);
//
// Every problem (malformed XML, dangling id, missing file, bad number, unknown material/light
// parameter or type) throws hf::Error with "file:line: what is wrong".
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hydra_core/render/scene.h"
#include "scene_io/scene_builder.h"

namespace hf {

std::unique_ptr<Scene> loadHydraScene(const std::string& path, const LoadOptions& opt = {});
// The XML of a Hydra file as a located document: the top-level elements are the root's children
// (parents not linked: call linkParents() once the tree is in place). Fails "file:line: malformed
// XML: ...".
ParamNode parseHydraXml(const std::string& bytes, const std::string& file);

}  // namespace hf
