// IES LM-63 photometric files (LM-63-1986/1991/1995/2002): TILT=NONE, photometric type C.
// The candela table is normalised to a maximum of 1 (as HydraCore3 does); the light's colour and
// multiplier give the peak intensity.
//
// Type C angles: the vertical angle θ is measured from the nadir (0° = straight down the
// luminaire's axis, 180° = up); the horizontal angle φ goes around that axis. Files give
// 0..90 / 0..180 / 90..180 vertical ranges and 0 (rotationally symmetric), 0..90 (quadrant
// symmetry), 0..180 (bilateral) or 0..360 horizontal ranges; eval() applies the symmetry.
#pragma once
#include <string>
#include <vector>

#include "hydra_core/base/error.h"

namespace hf {

struct IesProfile {
  std::vector<float> vertical;    // degrees, ascending
  std::vector<float> horizontal;  // degrees, ascending
  std::vector<float> values;      // [h * vertical.size() + v], normalised to max 1
  float maxCandela = 0;           // the peak of the file (candela multiplier applied)
  float lumens = 0;               // lumens per lamp from the file (-1 = absolute photometry)

  // Normalised intensity in direction (θ from nadir, φ around the axis), degrees; bilinear.
  float eval(float thetaDeg, float phiDeg) const;
  // ∫ eval dω over the sphere (steradians; 4π for an isotropic profile of value 1).
  float integral() const;
};

// Parses the text of an IES file; errors name "file:line".
IesProfile parseIes(const std::string& text, const std::string& file);

}  // namespace hf
