// What a render produced, as the command line reads it: the final image, the exact film behind it
// (for merging split renders), what two films must share to merge, and the extra outputs (e.g. the
// coefficient EXR). An Integrator (hydra_core/render/integrator.h) renders into its film and hands
// it out with film(); everything that is written is read from here.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "hydra_core/film/film.h"
#include "hydra_core/film/image.h"

namespace hf {

// What the command line passes to extraOutputs: header attributes for every file written (the
// render's description, samples, partial state) and whether to add the exact-sum layer (film.h) to
// files that hold a film (for `hydra-fourier merge`).
struct ExtraOutputOptions {
  std::vector<std::pair<std::string, std::string>> attributes;
  bool sumLayer = false;
};

class Film {
 public:
  virtual ~Film() = default;
  // Final image: linear sRGB (D65), 3 channels, camera exposure applied, of what has been added so
  // far.
  virtual Image image() const = 0;
  // Does now the work image() would otherwise do first (e.g. the deferred colour conversion), so
  // that it counts as render time. It may be called after any pass (checkpoints), and samples may
  // be added afterwards.
  virtual void finish() const {}
  // The exact film behind image() when it can be merged (film.h) and its channel names (RGB:
  // "R","G","B"); nullptr: no mergeable film.
  virtual const SampleFilm* samples() const { return nullptr; }
  virtual std::vector<std::string> channels() const { return {}; }
  // The scale image() applies to the mean of the samples (camera exposure).
  virtual float scale() const { return 1.0f; }
  // What determines the film's content besides the scene, the samples and the seed (renders merge
  // only when it is equal).
  virtual std::string description() const = 0;
  // Extra outputs next to outPath (e.g. "<stem>.coeffs.exr"): the path and the image of each
  // (o.attributes in every header). The command line commits them together with the main image,
  // all or none (writeExtraOutputs, scene_io/image/output_files.h).
  virtual std::vector<std::pair<std::string, Image>> extraOutputs(const std::string& outPath,
                                                                 const ExtraOutputOptions& o) const {
    return {};
  }
};

// The film of the integrators that add linear-sRGB samples (the wavelength integrators, fourier
// with framebuffer=rgb): exact RGB sums; the image is their mean times the exposure, and it merges
// exactly in RGB.
class LinearRGBFilm : public Film {
 public:
  // Clears the sums for a width x height render; `description` is what description() returns.
  void start(int width, int height, float exposure, std::string description) {
    sums_.resize(width, height);
    exposure_ = exposure;
    description_ = std::move(description);
  }
  RGBFilm& sums() { return sums_; }  // where the path tracer adds the samples
  Image image() const override { return sums_.image(exposure_); }
  const SampleFilm* samples() const override { return &sums_; }
  std::vector<std::string> channels() const override { return {"R", "G", "B"}; }
  float scale() const override { return exposure_; }
  std::string description() const override { return description_; }

 private:
  RGBFilm sums_;
  float exposure_ = 1;
  std::string description_;
};

}  // namespace hf
