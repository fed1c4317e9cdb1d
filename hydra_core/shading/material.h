// Material plugin interface (wavelength-style domains). The BSDF's directional part (sampling, pdf)
// is shared by every spectral representation; the spectral value is evaluated per domain:
//   eval()      here: RGB or n sampled wavelengths (SpectralQuery);
//   coefficient forms: materials/coefficient_material.h (a mixin the Fourier integrators look up
//   once per material; the core knows nothing of it).
// Conventions: all directions are world space, pointing away from the surface. eval() returns
// f(wo, wi) * |cos θi| (the cosine-weighted BSDF); for a delta lobe chosen by sample(), it returns
// the lobe's weight such that value / s.pdf is the path throughput factor. Throughput always
// updates as  beta *= eval(..) / pdf.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "hydra_core/base/math.h"
#include "hydra_core/base/registry.h"
#include "hydra_core/spectra/spectral_param.h"

namespace hf {

// The hit being shaded. Its TexturePoint part (texture.h) is where textures are evaluated:
//   p (world position), ng (geometric normal, unit; facing the incoming ray's side is NOT
//   enforced), ns (shading normal, unit), uv, wo, geometry, rays (ray queries), seed.
struct ShadingContext : TexturePoint {
  Frame frame;   // shading frame, frame.n = ns
  int triangle = -1;
  // dp/du, dp/dv of the triangle in world space (the uv tangent frame of bump and normal maps,
  // shading_normal.h); filled only for surfaces whose material has a normal perturbation, else 0.
  Vec3 dpdu, dpdv;
  // Length of the ray segment that arrived at p (volume absorption inside closed objects); 0 if unknown.
  float rayDistance = 0;
};

struct OpacityMask;          // opacity.h: cut-out opacity evaluated by the ray tracer
class NormalPerturbation;    // shading_normal.h: bump / normal map applied before shading

enum BSDFFlags : uint32_t {
  kReflection = 1u,
  kTransmission = 2u,
  kDiffuse = 4u,
  kGlossy = 8u,
  kSpecular = 16u,  // delta distribution: eval() only meaningful with the BSDFSample that chose it
};

struct BSDFSample {
  Vec3 wi;
  float pdf = 0;           // solid-angle pdf, or the discrete lobe probability for delta lobes
  uint32_t flags = 0;      // flags of the sampled lobe
  int lobe = 0;            // material-defined index of the sampled lobe
  float eta = 1;           // relative IOR crossed (transmission), for Russian roulette scaling
  bool wavelengthDependentDirection = false;  // dispersion: only the hero wavelength stays valid
};

class Material {
 public:
  virtual ~Material() = default;
  virtual std::string typeName() const = 0;
  virtual uint32_t flags() const = 0;  // union of lobe flags
  // Samples wi given wo. u.x/u.y drive the direction, uc picks a lobe; heroLambda (nm) is the
  // wavelength that drives dispersion (0 in the RGB domain). Returns false if no direction.
  virtual bool sample(const ShadingContext& sc, const Vec3& wo, float uc, Vec2 u, float heroLambda,
                      BSDFSample& s) const = 0;
  // Solid-angle pdf of sampling wi with sample() (non-delta lobes only).
  virtual float pdf(const ShadingContext& sc, const Vec3& wo, const Vec3& wi) const = 0;
  // Cosine-weighted BSDF value in a wavelength-style domain (see top of file). s is the sample that
  // produced wi when wi came from sample() (required for delta lobes), else nullptr.
  virtual void eval(const ShadingContext& sc, const Vec3& wo, const Vec3& wi, const BSDFSample* s,
                    const SpectralQuery& q, float* out) const = 0;
  // Emission defined by the material itself (hydra_material <emission>), or nullptr. The surface's
  // radiance is provided by the area light tied to the mesh; this only exposes the parameter.
  virtual const SpectralParam* emission() const { return nullptr; }
  // False when the emission is seen only by paths without a diffuse bounce (Hydra's cast_gi = 0:
  // it shows to the camera and through specular / glossy chains, lights nothing diffuse). Honoured
  // for material emission that no light represents (path_tracer.h).
  virtual bool emissionCastsGI() const { return true; }
  // Cut-out opacity (alpha test) honoured by camera, bounce and shadow rays (opacity.h), or nullptr
  // for an opaque surface. Asked once when the acceleration structure is built.
  virtual const OpacityMask* opacity() const { return nullptr; }
  // Shading-normal perturbation (bump / normal map, shading_normal.h) that the path tracer applies
  // to the ShadingContext before sample/eval/pdf, or nullptr.
  virtual const NormalPerturbation* normalPerturbation() const { return nullptr; }
  // True for a material whose shadows HydraCore2 lets light through when a scene turns caustics off
  // (<method_caustic>none</method_caustic>: its refracting transparent materials). That mode is not
  // implemented; the scene builder warns when a scene asks for it and has such a material.
  virtual bool shadowsPassLightWithoutCaustics() const { return false; }
};

class Scene;

// What a material plugin reads its parameters from: one <material> element of a Hydra XML file.
// Parameter names are element paths below the material ("alpha", "diffuse/color",
// "reflectivity/glossiness"). Everything read is marked used; finish() fails with file:line on any
// child element or attribute that no plugin read (typos never pass silently).
class MaterialInput {
 public:
  virtual ~MaterialInput() = default;
  virtual int id() const = 0;
  virtual const std::string& name() const = 0;
  virtual SourceLoc loc() const = 0;                       // the <material> element
  virtual SourceLoc loc(const std::string& path) const = 0; // a child (or the material if absent)
  virtual bool has(const std::string& path) const = 0;
  // <path val="..."/> (or the element text) as 1 float; Vec3 accepts 1 or 3 numbers.
  virtual float getFloat(const std::string& path, float def) = 0;
  virtual Vec3 getVec3(const std::string& path, const Vec3& def) = 0;
  // An attribute of a child element, e.g. getAttr("bsdf", "type", "lambert").
  virtual std::string getAttr(const std::string& path, const std::string& attr, const std::string& def) = 0;
  // A spectral parameter: val (1 or 3 numbers; 3 -> RGB upsampled per usage), optional
  // <spectrum id type="ref"/> (replaces the value in spectral modes; the value is kept as its
  // RGB stand-in) and optional <texture id type="texref" .../> (multiplies).
  virtual SpectralParam getSpectral(const std::string& path, const SpectralParam& def, RGBUsage usage) = 0;
  // The texture of <path><texture .../></path> (or of <path> itself when it is a <texture>), decoded
  // with `gamma` instead of its input_gamma when gamma > 0, with its input_gamma or else 1 (data
  // maps such as normal maps) when gamma < 0, with input_gamma or 2.2 when gamma = 0; false when
  // there is none. The default implementation knows no textures.
  virtual bool getTexture(const std::string& path, TextureRef& out, float gamma = 0.0f) {
    (void)path, (void)out, (void)gamma;
    return false;
  }
  // A material whose id is the attribute `attr` of the element `path` ("" = the <material> itself),
  // e.g. hydra_blend's node_top="3"; nullptr when the attribute is absent. The default knows none.
  virtual const Material* getMaterialAttr(const std::string& path, const std::string& attr) {
    (void)path, (void)attr;
    return nullptr;
  }
  // A reference to another material by id attribute of the child (blend: "bsdf_1").
  virtual const Material* getMaterial(const std::string& path) = 0;
  // A recognised feature that this plugin does not implement: a located warning (at `path`'s
  // element) saying what is done instead; under --strict an error. `kind` groups repeats
  // (e.g. "hydra_material/translucency"). See diagnostics.h.
  virtual void unsupported(const std::string& path, const std::string& kind, const std::string& whatIsDoneInstead) = 0;
  // A file named by a loc attribute (e.g. <fresnel type="neural" loc="film.hfnn"/>): its path
  // resolved like the loader's other files (relative to the scene's folder / -scn_dir), and its
  // bytes (through the loader's virtual file system, LoadOptions::readFile). Inputs without files
  // (glTF, code) fail "file references are not supported here".
  virtual std::string resolvePath(const std::string& loc) const { return loc; }
  virtual std::string readFile(const std::string& loc) const {
    fail(this->loc(), "material '" + name() + "': file references (" + loc + ") are not supported here");
  }
};

using MaterialRegistry = Registry<Material, MaterialInput&>;
#define HF_REGISTER_MATERIAL(CLASS, NAME, DESC) HF_REGISTER(::hf::MaterialRegistry, CLASS, NAME, DESC)

}  // namespace hf
