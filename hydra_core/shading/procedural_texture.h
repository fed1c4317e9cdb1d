// Procedural texture plugins: native implementations of the procedural textures that the Hydra
// 3ds Max exporter writes as C source (textures_lib <texture type="proc"><code file="…/NAME.c"
// loc="data/proctex_N.c">). The C code is never executed: a plugin registered under the file's
// base name (HF_REGISTER_PROCEDURAL(Class, "falloff", ...) for "falloff.c") computes the same
// thing at the hit (texture.h ProceduralTexture, TexturePoint). A referenced procedural texture
// with no plugin is a located warning and the parameter is rendered untextured.
//
// Shipped (textures/*.cpp): falloff, hexaplanar, AmbOcc.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "hydra_core/base/registry.h"
#include "hydra_core/shading/texture.h"

namespace hf {

// What a procedural texture plugin reads: the arguments of one <texture type="texref_proc">
// reference, <arg id name type size val/>, and its other child elements (<ao length …/>).
// Arguments the plugin does not read are reported by the loader (a located warning: the
// exporter's version of the file has parameters the native implementation does not know).
class ProceduralInput {
 public:
  virtual ~ProceduralInput() = default;
  virtual const std::string& file() const = 0;  // the exporter's file name, e.g. "AmbOcc.c"
  virtual SourceLoc loc() const = 0;            // the <texture type="texref_proc"> reference
  virtual bool has(const std::string& arg) const = 0;
  // A float / float3 / float4 argument: exactly def.size() numbers (a wrong count is an error);
  // def when the argument is absent.
  virtual std::vector<float> getFloats(const std::string& arg, const std::vector<float>& def) = 0;
  // A sampler2D argument (val = a textures_lib image id; -1 or absent: none, which reads as white
  // (1, 1, 1, 1), as HydraCore2's texture2D does for an invalid id).
  virtual TextureRef getTexture(const std::string& arg) = 0;
  // An attribute of a child element of the reference (e.g. getAttr("ao", "length", "0")); the
  // element is then read (not reported).
  virtual bool hasElement(const std::string& elem) const = 0;
  virtual std::string getAttr(const std::string& elem, const std::string& attr, const std::string& def) = 0;
  // A recognised feature this plugin does not implement (a located warning; error under --strict).
  virtual void unsupported(const std::string& kind, const std::string& whatIsDoneInstead) = 0;
  // A key of this reference that is a function of the scene file alone (the textures_lib id and
  // the reference's ordinal among the file's procedural references), distinct for the references
  // of one scene: the stream of a texture's random numbers (AmbOcc's rays). Never key random
  // numbers by an address (`this`): addresses change from run to run (ASLR) and between loads,
  // and the image for a seed must not.
  virtual uint64_t streamKey() const = 0;
};

using ProceduralRegistry = Registry<ProceduralTexture, ProceduralInput&>;
#define HF_REGISTER_PROCEDURAL(CLASS, NAME, DESC) HF_REGISTER(::hf::ProceduralRegistry, CLASS, NAME, DESC)

// The white RGBA of an absent sampler2D.
inline Vec4 sampleOrWhite(const TextureRef& t, Vec2 uv) { return t.texture ? t.sample(uv) : Vec4{1.0f, 1.0f, 1.0f, 1.0f}; }

}  // namespace hf
