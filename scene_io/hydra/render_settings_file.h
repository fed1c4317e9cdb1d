// A small sidecar XML with render settings for scenes whose format has none (glTF), given with
// -settings FILE:
//   <render_settings>                       (or <render_lib><render_settings>...</render_lib>)
//     <width val="640"/> <height val="480"/> <trace_depth val="8"/> <diff_trace_depth val="4"/>
//     <maxRaysPerPixel val="256"/>
//     <integrator type="fourier"><coefficients val="12"/></integrator>
//   </render_settings>
// Elements take val="..." or text, as in Hydra XML; each one given overrides the scene's value. The
// settings are read as a scene's <render_settings> are (scene_io/scene_builder.h applyRenderSettings):
// the same checks and messages; an unknown element is a located warning naming the nearest known
// one, returned, and an error when `strict`.
#pragma once
#include <string>

#include "hydra_core/base/diagnostics.h"
#include "hydra_core/render/scene.h"

namespace hf {

std::vector<Warning> applyRenderSettingsFile(const std::string& path, RenderSettings& settings,
                                             IntegratorSpec& integrator, bool strict = false);

}  // namespace hf
