// The render command line as one table (docs/cli.md#render-options): each option's spellings, the
// shape of its value, its --help text and the setting it fills. The table drives the parser
// (parseRenderArgs) and the option list of --help (printRenderOptions); the option table of
// docs/cli.md lists the same options in the same order (tests/core/test_cli_options.cpp checks all
// three agree).
//
// Spelling rules, for every option but -D: one dash or two (`-spp 64`, `--spp 64`); an option with a
// value also as `--spp=64`; a name with a dash also with an underscore (`--spp_range`). -D is
// `-D name=value` or `-Dname=value`.
#pragma once
#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "tools/embedded_scene.h"

namespace hf::cli {

inline constexpr const char* kDefaultOutput = "hydra_fourier_default.png";

// The settings of the render command line, as given (nothing is resolved against the scene here).
struct RenderArgs {
  std::string in, out, scnDir, integrator, camera, settings;
  std::optional<int> spp, width, height, threads, channels, camId;
  std::optional<uint64_t> seed;
  std::optional<std::string> sppRange;              // --spp-range A:B
  std::optional<double> timeLimit, checkpoint;      // seconds
  std::optional<uint64_t> maxMemory;                // bytes
  std::vector<std::pair<std::string, std::string>> defines;  // -D k=v, in order
  bool spectral = false, quiet = false, help = false, version = false, listPlugins = false, strict = false,
       noDefaultLight = false, cpuFeatures = false;
  float gamma = 0;  // 0 = sRGB curve for 8-bit outputs
  std::map<std::string, std::string> spelled;  // option (its first name) -> as typed ("--channels"), for messages
  // The option as the user typed it ("--channels"), or its first spelling ("-channels").
  std::string flag(const std::string& name) const {
    auto it = spelled.find(name);
    return it == spelled.end() ? "-" + name : it->second;
  }
};

// A bad command line: reported with a pointer to --help, exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The shape of an option's value and how it is checked.
enum class OptionValue {
  None,         // a flag
  Text,         // any string
  Integer,      // a decimal integer in [lo, hi]
  Seconds,      // a positive finite number
  Bytes,        // 8G, 512M, 100k, 123456
  SampleRange,  // A:B, 0 <= A < B <= 2^24
  Gamma,        // srgb | sRGB | a positive number
  Define,       // name=value (-D)
};

// The setting an option fills.
using OptionTarget =
    std::variant<bool RenderArgs::*, std::string RenderArgs::*, std::optional<std::string> RenderArgs::*,
                 std::optional<int> RenderArgs::*, std::optional<uint64_t> RenderArgs::*,
                 std::optional<double> RenderArgs::*, float RenderArgs::*,
                 std::vector<std::pair<std::string, std::string>> RenderArgs::*>;

struct RenderOption {
  // As --help and docs/cli.md write them: the first is the option's name, the others aliases
  // ("--quiet", "-q"). Each is accepted with one dash or two, and with '_' for '-' (see above).
  std::vector<std::string> spellings;
  std::string metavar;  // the value's placeholder ("FILE", "N"); empty for a flag
  OptionValue value = OptionValue::None;
  long long lo = 0, hi = 0;  // OptionValue::Integer: the accepted range
  OptionTarget target;
  std::string help;  // --help text; '\n' starts a continuation line

  // The first spelling without its dashes ("spp-range"): the key of RenderArgs::spelled.
  std::string name() const { return spellings.front().substr(spellings.front().find_first_not_of('-')); }
  // "-in FILE", "--quiet": a spelling with the placeholder.
  std::string label() const { return metavar.empty() ? spellings.front() : spellings.front() + " " + metavar; }
};

// Every render option, in the order of --help and docs/cli.md.
inline const std::vector<RenderOption>& renderOptions() {
  using A = RenderArgs;
  using V = OptionValue;
  static const std::vector<RenderOption> table = {
      {{"-in"}, "FILE", V::Text, 0, 0, &A::in,
       std::string("Hydra XML scene, or a glTF 2.0 .gltf/.glb (default: the embedded spectral\nCornell box,\n") +
           embedded::kDefaultScene + ")"},
      {{"-out"}, "FILE", V::Text, 0, 0, &A::out,
       std::string("output image by extension: .exr (linear float), .png/.jpg/.bmp (8 bit,\nsRGB, clamped); "
                   "default: <scene name>.png, or ") +
           kDefaultOutput + "\nfor the built-in scene"},
      {{"-spp"}, "N", V::Integer, 1, 1 << 24, &A::spp, "samples per pixel (overrides <maxRaysPerPixel>)"},
      {{"-width"}, "W", V::Integer, 1, 1 << 15, &A::width,
       "image width (overrides <width> of <render_settings>; alone, the height\nfollows the scene's aspect ratio)"},
      {{"-height"}, "H", V::Integer, 1, 1 << 15, &A::height,
       "image height (overrides <height> of <render_settings>; alone, the width\nfollows the scene's aspect ratio)"},
      {{"-integrator"}, "NAME", V::Text, 0, 0, &A::integrator,
       "a registered integrator (see below), or HydraCore3's naivept|shadowpt|mispt,\nwhich sets the integrator's "
       "`mode` parameter"},
      {{"-D"}, "name=value", V::Define, 0, 0, &A::defines,
       "integrator parameter (repeatable; unknown names are an error)"},
      {{"--spectral"}, "", V::None, 0, 0, &A::spectral,
       "HydraCore3 compatibility: render spectrally (an 'rgb' scene integrator\nbecomes 'spectral'); the default is "
       "already spectral"},
      {{"-scn_dir"}, "DIR", V::Text, 0, 0, &A::scnDir,
       "base folder of the scene's relative paths (default: the scene's folder)"},
      {{"-gamma"}, "2.2|srgb", V::Gamma, 0, 0, &A::gamma,
       "8-bit output curve: pure power 2.2, or the sRGB curve (default)"},
      {{"-channels"}, "N", V::Integer, 1, 1024, &A::channels, "1: luminance, 3: RGB (default), 4: RGBA (alpha 1)"},
      {{"-cam_id"}, "K", V::Integer, 0, 1 << 20, &A::camId,
       "camera (Hydra XML: only 0; glTF: index into the file's cameras)"},
      {{"--camera"}, "NAME", V::Text, 0, 0, &A::camera, "glTF: the camera (or camera node) of that name"},
      {{"-settings"}, "FILE", V::Text, 0, 0, &A::settings,
       "XML with <render_settings> (width, height, trace_depth, diff_trace_depth,\nmaxRaysPerPixel, <integrator>), "
       "overriding the scene's"},
      {{"--no-default-light"}, "", V::None, 0, 0, &A::noDefaultLight,
       "glTF without lights: do not add the default white environment"},
      {{"--threads"}, "N", V::Integer, 1, 4096, &A::threads, "worker threads (default: all cores)"},
      {{"--seed"}, "S", V::Integer, 0, 1LL << 62, &A::seed,
       "random seed (default 0; renders are deterministic per seed)"},
      {{"--quiet", "-q"}, "", V::None, 0, 0, &A::quiet, "no progress bar, no summary"},
      {{"--strict"}, "", V::None, 0, 0, &A::strict,
       "a recognised but unimplemented scene feature is an error, not a warning"},
      {{"--spp-range"}, "A:B", V::SampleRange, 0, 0, &A::sppRange,
       "render only samples A..B-1 of every pixel (a part of a split render;\nEXR outputs carry exact sums: `merge` "
       "of the parts = the unsplit render)"},
      {{"--time-limit"}, "SECONDS", V::Seconds, 0, 0, &A::timeLimit,
       "stop at this time (from the start), write the image, report the spp reached"},
      {{"--checkpoint"}, "SECONDS", V::Seconds, 0, 0, &A::checkpoint,
       "write the current image (and coefficient EXR) every SECONDS"},
      {{"--max-memory"}, "SIZE", V::Bytes, 0, 0, &A::maxMemory,
       "refuse a render estimated above SIZE (8G, 512M; default: available memory)"},
      {{"--cpu-features"}, "", V::None, 0, 0, &A::cpuFeatures,
       "the CPU's SIMD features and the coefficient kernels in use (HF_SIMD=sse2|avx2|\navx512|auto caps the "
       "level; see docs/cli.md)"},
      {{"--list-plugins"}, "", V::None, 0, 0, &A::listPlugins, "list integrators, materials, lights and commands"},
      {{"--version"}, "", V::None, 0, 0, &A::version,
       "the version, the compiler and the coefficient kernels in use"},
      {{"--help", "-h"}, "", V::None, 0, 0, &A::help, "this text"},
  };
  return table;
}

// Parses argv[1..argc-1] by the table; throws UsageError. `commands`: the sub-command names, for
// the message about a bare word that is no scene.
RenderArgs parseRenderArgs(int argc, char** argv, const std::vector<std::string>& commands);
// The option lines of --help, one option (with its aliases) per entry.
void printRenderOptions(std::ostream& os);

}  // namespace hf::cli
