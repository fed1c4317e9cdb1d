// hydra-fourier: the command-line renderer. docs/cli.md documents every flag.
//
//   hydra-fourier                                  render the embedded Cornell box -> ./hydra_fourier_default.png
//   hydra-fourier -in scene.xml -out img.exr [-spp N] [-width W -height H] [-integrator NAME] [-D k=v]...
//   hydra-fourier COMMAND args...                  a registered sub-command (validate, compare, ...)
//   hydra-fourier --list-plugins | --help
//
// HydraCore3 command lines work unchanged (-in -out -spp -width -height -scn_dir -integrator mispt
// --spectral -gamma -channels -cam_id). Exit status: 0 success, 1 error (scene, parameter, I/O; the
// message is "hydra-fourier: file:line: what is wrong" and no output file is written), 2 bad command line.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <tbb/global_control.h>

#include "embedded_scene.h"
#include "render_driver.h"
#include "hydra_core/base/error.h"
#include "hydra_core/base/exact_sum.h"
#include "scene_io/gltf/gltf_loader.h"
#include "scene_io/hydra/hydra_loader.h"
#include "scene_io/hydra/render_settings_file.h"
#include "hydra_core/shading/spectral_texture.h"
#include "hydra_core/film/image.h"
#include "hydra_core/render/integrator.h"
#include "scene_io/image/output_files.h"
#include "hydra_core/shading/light.h"
#include "hydra_core/shading/material.h"
#include "hydra_core/render/scene.h"
#include "hydra_fourier/simd.h"

namespace fs = std::filesystem;

namespace {

constexpr const char* kProgram = "hydra-fourier";
constexpr const char* kDefaultOutput = "hydra_fourier_default.png";
// HydraCore3's -integrator values; for us they are the `mode` parameter of the path integrators.
const std::vector<std::string> kHydraModes = {"naivept", "shadowpt", "mispt"};

// A bad command line: reported with a pointer to --help, exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Args {
  std::string in, out, scnDir, integrator, camera, settings;
  std::optional<int> spp, width, height, threads, channels, camId;
  std::optional<uint64_t> seed;
  std::optional<std::string> sppRange;              // --spp-range A:B
  std::optional<double> timeLimit, checkpoint;      // seconds
  std::optional<uint64_t> maxMemory;                // bytes
  std::vector<std::pair<std::string, std::string>> defines;  // -D k=v, in order
  bool spectral = false, quiet = false, help = false, version = false, listPlugins = false, strict = false, noDefaultLight = false;
  bool cpuFeatures = false;
  float gamma = 0;  // 0 = sRGB curve for 8-bit outputs
  std::map<std::string, std::string> spelled;  // option name -> as typed ("--channels"), for messages
  std::string flag(const std::string& name) const {
    auto it = spelled.find(name);
    return it == spelled.end() ? "-" + name : it->second;
  }
};

long long parseInteger(const std::string& flag, const std::string& v, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE)
    throw UsageError("option " + flag + " expects an integer, got '" + v + "'");
  if (x < lo || x > hi)
    throw UsageError("option " + flag + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "], got " + v);
  return x;
}

double parseSeconds(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(x > 0) || !std::isfinite(x))
    throw UsageError("option " + flag + " expects a positive number of seconds, got '" + v + "'");
  return x;
}

Args parseArgs(int argc, char** argv) {
  Args a;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    auto value = [&](const std::string& flag) -> std::string {
      if (i + 1 >= argc) throw UsageError("option " + flag + " needs a value");
      return argv[++i];
    };
    if (arg.size() < 2 || arg[0] != '-') {
      positional.push_back(arg);
      continue;
    }
    // -D k=v, -Dk=v
    if (arg == "-D" || (arg.rfind("-D", 0) == 0 && arg.rfind("--", 0) != 0)) {
      std::string kv = arg == "-D" ? value("-D") : arg.substr(2);
      size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0)
        throw UsageError("-D expects name=value, got '" + kv + "'");
      a.defines.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
      continue;
    }
    // Every other option may be written with one dash or two (HydraCore3 mixes both).
    std::string name = arg.substr(arg[1] == '-' ? 2 : 1);
    std::string inlineValue;
    bool hasInline = false;
    if (size_t eq = name.find('='); eq != std::string::npos) {  // --spp=64
      inlineValue = name.substr(eq + 1);
      name = name.substr(0, eq);
      hasInline = true;
    }
    // Messages name the option as it was typed (-spp, --spp or --spp=...).
    const std::string flag = hasInline ? arg.substr(0, arg.find('=')) : arg;
    auto val = [&]() { return hasInline ? inlineValue : value(flag); };
    a.spelled[name] = flag;
    if (name == "in") a.in = val();
    else if (name == "out") a.out = val();
    else if (name == "scn_dir") a.scnDir = val();
    else if (name == "integrator") a.integrator = val();
    else if (name == "spp") a.spp = int(parseInteger(flag, val(), 1, 1 << 24));
    else if (name == "width") a.width = int(parseInteger(flag, val(), 1, 1 << 15));
    else if (name == "height") a.height = int(parseInteger(flag, val(), 1, 1 << 15));
    else if (name == "threads") a.threads = int(parseInteger(flag, val(), 1, 4096));
    else if (name == "seed") a.seed = uint64_t(parseInteger(flag, val(), 0, (1LL << 62)));
    else if (name == "channels") a.channels = int(parseInteger(flag, val(), 1, 1024));
    else if (name == "cam_id") a.camId = int(parseInteger(flag, val(), 0, 1 << 20));
    else if (name == "camera") a.camera = val();
    else if (name == "settings") a.settings = val();
    else if (name == "spp-range" || name == "spp_range") {
      std::string r = val();
      hf::cli::SampleRange sr;
      if (!hf::cli::parseSampleRange(r, sr))
        throw UsageError("option " + flag + " expects A:B with 0 <= A < B <= 16777216 (samples A..B-1), got '" + r + "'");
      a.sppRange = r;
    } else if (name == "time-limit" || name == "time_limit") a.timeLimit = parseSeconds(flag, val());
    else if (name == "checkpoint") a.checkpoint = parseSeconds(flag, val());
    else if (name == "max-memory" || name == "max_memory") {
      std::string m = val();
      uint64_t b = 0;
      if (!hf::cli::parseBytes(m, b))
        throw UsageError("option " + flag + " expects a size such as 8G, 512M or 1000000 (bytes), got '" + m + "'");
      a.maxMemory = b;
    }
    else if (name == "gamma") {
      std::string g = val();
      if (g == "srgb" || g == "sRGB") {
        a.gamma = 0;
      } else {
        char* end = nullptr;
        float x = std::strtof(g.c_str(), &end);
        if (g.empty() || *end != '\0' || !(x > 0.0f) || !std::isfinite(x))
          throw UsageError("option " + flag + " expects 'srgb' or a positive number (e.g. 2.2), got '" + g + "'");
        a.gamma = x;
      }
    } else if (hasInline) {
      throw UsageError("option " + arg.substr(0, arg.find('=')) + " takes no value");
    } else if (name == "spectral") a.spectral = true;
    else if (name == "no-default-light" || name == "no_default_light") a.noDefaultLight = true;
    else if (name == "quiet" || name == "q") a.quiet = true;
    else if (name == "strict") a.strict = true;
    else if (name == "help" || name == "h") a.help = true;
    else if (name == "version") a.version = true;
    else if (name == "list-plugins" || name == "list_plugins") a.listPlugins = true;
    else if (name == "cpu-features" || name == "cpu_features") a.cpuFeatures = true;
    else throw UsageError("unknown option '" + arg + "'");
  }
  if (!positional.empty()) {
    // `hydra-fourier scene.xml` is accepted as `-in scene.xml`.
    if (positional.size() > 1 || !a.in.empty())
      throw UsageError("unexpected argument '" + positional.back() + "' (sub-commands are: " +
                       hf::joinNames(hf::CommandRegistry::instance().names()) + ")");
    if (positional[0] == "help") {
      a.help = true;
    } else {
      std::error_code ec;
      // A bare word that is no file and has no extension is most likely a mistyped sub-command.
      if (fs::path(positional[0]).extension().empty() && !fs::exists(positional[0], ec))
        throw UsageError("unknown command '" + positional[0] + "'; commands are: " +
                         hf::joinNames(hf::CommandRegistry::instance().names()));
      a.in = positional[0];
    }
  }
  return a;
}

// ------------------------------------------------------------------------------------------------
// Help and plugin listing

template <class R>
void printRegistry(std::ostream& os, const char* title, const R& reg) {
  os << title << ":\n";
  size_t w = 0;
  for (const auto& [name, e] : reg.entries()) w = std::max(w, name.size());
  if (reg.entries().empty()) os << "  (none)\n";
  for (const auto& [name, e] : reg.entries())
    os << "  " << name << std::string(w - name.size() + 2, ' ') << e.description << "\n";
}

void listPlugins(std::ostream& os) {
  printRegistry(os, "integrators", hf::IntegratorRegistry::instance());
  printRegistry(os, "materials", hf::MaterialRegistry::instance());
  printRegistry(os, "lights", hf::LightRegistry::instance());
  printRegistry(os, "commands", hf::CommandRegistry::instance());
}

void printUsage(std::ostream& os) {
  os << "usage: " << kProgram << " [options]                 render a scene (no options: the built-in Cornell box)\n"
     << "       " << kProgram << " COMMAND [args]           run a sub-command (" << kProgram
     << " COMMAND --help for its usage)\n"
     << "       " << kProgram << " --list-plugins | --help\n\n"
     << "Render options (one or two leading dashes; HydraCore3 command lines work unchanged):\n"
     << "  -in FILE             Hydra XML scene, or a glTF 2.0 .gltf/.glb (default: the embedded spectral\n"
     << "                       Cornell box,\n"
     << "                       " << hf::embedded::kDefaultScene << ")\n"
     << "  -out FILE            output image by extension: .exr (linear float), .png/.jpg/.bmp (8 bit,\n"
     << "                       sRGB, clamped); default: <scene name>.png, or " << kDefaultOutput << "\n"
     << "                       for the built-in scene\n"
     << "  -spp N               samples per pixel (overrides <maxRaysPerPixel>)\n"
     << "  -width W -height H   image size (override <width>/<height> of <render_settings>)\n"
     << "  -integrator NAME     a registered integrator (see below), or HydraCore3's naivept|shadowpt|mispt,\n"
     << "                       which sets the integrator's `mode` parameter\n"
     << "  -D name=value        integrator parameter (repeatable; unknown names are an error)\n"
     << "  --spectral           HydraCore3 compatibility: render spectrally (an 'rgb' scene integrator\n"
     << "                       becomes 'spectral'); the default is already spectral\n"
     << "  -scn_dir DIR         base folder of the scene's relative paths (default: the scene's folder)\n"
     << "  -gamma 2.2|srgb      8-bit output curve: pure power 2.2, or the sRGB curve (default)\n"
     << "  -channels N          1: luminance, 3: RGB (default), 4: RGBA (alpha 1)\n"
     << "  -cam_id K            camera (Hydra XML: only 0; glTF: index into the file's cameras)\n"
     << "  --camera NAME        glTF: the camera (or camera node) of that name\n"
     << "  -settings FILE       XML with <render_settings> (width, height, trace_depth, diff_trace_depth,\n"
     << "                       maxRaysPerPixel, <integrator>), overriding the scene's\n"
     << "  --no-default-light   glTF without lights: do not add the default white environment\n"
     << "  --threads N          worker threads (default: all cores)\n"
     << "  --seed S             random seed (default 0; renders are deterministic per seed)\n"
     << "  --quiet              no progress bar, no summary\n"
     << "  --spp-range A:B      render only samples A..B-1 of every pixel (a part of a split render;\n"
     << "                       EXR outputs carry exact sums: `merge` of the parts = the unsplit render)\n"
     << "  --time-limit SECONDS stop at this time (from the start), write the image, report the spp reached\n"
     << "  --checkpoint SECONDS write the current image (and coefficient EXR) every SECONDS\n"
     << "  --max-memory SIZE    refuse a render estimated above SIZE (8G, 512M; default: available memory)\n"
     << "  --strict             a recognised but unimplemented scene feature is an error, not a warning\n"
     << "  --list-plugins       list integrators, materials, lights and commands\n"
     << "  --version            the version, the compiler and the coefficient kernels in use\n"
     << "  --cpu-features       the CPU's SIMD features and the coefficient kernels in use (HF_SIMD=sse2|avx2|\n"
     << "                       avx512|auto caps the level; see docs/cli.md)\n"
     << "  --help               this text\n\n"
     << "Scene integrator: <render_settings><integrator type=\"NAME\"> chooses it (default 'spectral');\n"
     << "its child elements are its parameters, -D overrides them.\n\n"
     << "Progressive: passes of increasing spp; SIGINT/SIGTERM writes the image of the passes done (marked\n"
     << "partial) and exits 3; a second signal exits at once (128+signal) leaving earlier files untouched.\n\n"
     << "Exit status: 0 done (also when --time-limit stopped it), 1 error (no output written), 2 bad\n"
     << "command line, 3 interrupted (partial image written), 130/143 interrupted before anything was written.\n\n";
  printRegistry(os, "integrators", hf::IntegratorRegistry::instance());
  os << "\n";
  printRegistry(os, "commands", hf::CommandRegistry::instance());
}

// ------------------------------------------------------------------------------------------------
// Rendering

std::string lower(std::string s) {
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Checks the output path before any work: a known extension and an existing folder.
void checkOutputPath(const std::string& out) {
  std::string ext = lower(fs::path(out).extension().string());
  static const std::vector<std::string> ok = {".exr", ".png", ".jpg", ".jpeg", ".bmp"};
  if (std::find(ok.begin(), ok.end(), ext) == ok.end())
    throw UsageError("output '" + out + "': unknown image format '" + ext + "'; use .exr, .png, .jpg or .bmp");
  fs::path dir = fs::path(out).parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec))
    hf::fail("cannot write '" + out + "': folder '" + dir.string() + "' does not exist");
}

// The loader's virtual file system: "<embedded>/..." from the executable, everything else from disk
// (nullopt = let the loader read the disk itself).
std::optional<std::string> readVirtual(const std::string& path) {
  if (hf::embedded::isEmbeddedPath(path)) return hf::embedded::read(path);
  return std::nullopt;
}

int render(const Args& a) {
  using clock = std::chrono::steady_clock;
  if (const std::string& note = hf::fourier::simdSelection().note; !note.empty())
    std::cerr << kProgram << ": warning: " << note << "\n";
  const bool builtin = a.in.empty();
  const std::string scenePath = builtin ? hf::embedded::kDefaultScene : a.in;
  std::string out = a.out;
  if (out.empty()) out = builtin ? kDefaultOutput : fs::path(scenePath).stem().string() + ".png";
  const std::string ext = lower(fs::path(out).extension().string());
  checkOutputPath(out);
  const int channels = a.channels.value_or(3);
  if (channels != 1 && channels != 3 && channels != 4)
    throw UsageError(a.flag("channels") + " " + std::to_string(channels) +
                     ": only 1 (luminance), 3 (RGB) and 4 (RGBA) are supported (HydraCore3's multi-spectral "
                     "channel output is not)");
  const bool gltf = !builtin && hf::isGltfPath(scenePath);
  if (a.camId && *a.camId != 0 && !gltf)
    throw UsageError(a.flag("cam_id") + " " + std::to_string(*a.camId) + ": only camera 0 is supported (the scene's first camera)");
  if (!a.camera.empty() && !gltf) throw UsageError("--camera NAME applies to glTF scenes only");
  if (a.noDefaultLight && !gltf) throw UsageError("--no-default-light applies to glTF scenes only");

  // Integrator selection from the command line, checked before loading the scene.
  const hf::SourceLoc cmdline{"command line", 0};
  const auto& integrators = hf::IntegratorRegistry::instance();
  bool integratorIsType = false, integratorIsMode = false;
  if (!a.integrator.empty()) {
    integratorIsType = integrators.has(a.integrator);
    integratorIsMode = std::find(kHydraModes.begin(), kHydraModes.end(), a.integrator) != kHydraModes.end();
    if (!integratorIsType && !integratorIsMode)
      throw UsageError("unknown integrator '" + a.integrator + "'; valid choices are: " +
                       hf::joinNames(integrators.names()) + " (integrators), " + hf::joinNames(kHydraModes) +
                       " (HydraCore3 modes, set the `mode` parameter)");
  }

  std::optional<tbb::global_control> threadLimit;
  if (a.threads) threadLimit.emplace(tbb::global_control::max_allowed_parallelism, size_t(*a.threads));

  auto t0 = clock::now();
  hf::LoadOptions lo;
  lo.sceneDir = a.scnDir;
  if (builtin && lo.sceneDir.empty()) lo.sceneDir = "<embedded>/cornell";
  lo.readFile = readVirtual;
  lo.strict = a.strict;
  std::unique_ptr<hf::Scene> scene;
  if (gltf) {
    hf::GltfOptions go;
    if (a.camId) go.cameraIndex = *a.camId;
    go.camera = a.camera;
    go.defaultLight = !a.noDefaultLight;
    go.strict = a.strict;
    hf::SceneDescription desc = hf::describeGltf(scenePath, go);
    if (!a.quiet)
      for (const auto& n : desc.notes) std::cerr << kProgram << ": " << n << "\n";
    std::string dir = fs::path(scenePath).parent_path().string();
    scene = hf::buildScene(std::move(desc), dir.empty() ? "." : dir);
  } else {
    scene = hf::loadHydraScene(scenePath, lo);
  }
  if (!a.settings.empty())
    for (const hf::Warning& w : hf::applyRenderSettingsFile(a.settings, scene->settings, scene->integrator, a.strict))
      scene->warnings.push_back(w);
  // Warnings are part of the result, printed even with --quiet.
  for (const std::string& w : hf::summarizeWarnings(scene->warnings)) std::cerr << kProgram << ": " << w << "\n";
  double loadSeconds = std::chrono::duration<double>(clock::now() - t0).count();

  // Resolve the integrator: the scene's <integrator type> and parameters, then the command line.
  std::string type = scene->integrator.type.empty() ? "spectral" : scene->integrator.type;
  hf::SourceLoc typeLoc = scene->integrator.loc;
  hf::ParamSet params = scene->integrator.params;
  std::vector<std::string> notes;
  auto replaceType = [&](const std::string& newType, const std::string& why) {
    if (newType == type) return;
    if (!params.names().empty())
      notes.push_back("integrator '" + newType + "' (" + why + ") replaces the scene's '" + type +
                      "'; the scene's integrator parameters are ignored: " + hf::joinNames(params.names()));
    params = hf::ParamSet();
    type = newType;
    typeLoc = cmdline;
  };
  if (integratorIsType) replaceType(a.integrator, a.flag("integrator"));
  else if (a.spectral && type == "rgb") replaceType("spectral", a.flag("spectral"));
  if (integratorIsMode) params.set("mode", a.integrator, cmdline);
  for (const auto& [k, v] : a.defines) params.set(k, v, cmdline);

  std::unique_ptr<hf::Integrator> integrator = integrators.create("integrator", type, typeLoc, params);
  params.checkUnused("integrator '" + type + "'");
  for (const std::string& w : integrator->warnings()) std::cerr << kProgram << ": warning: " << w << "\n";

  // Resolution and samples: the scene's settings unless overridden.
  // One of -width/-height alone keeps the scene's aspect ratio (the other follows, rounded, at
  // least 1); both given set the size as written.
  const int sceneW = scene->settings.width, sceneH = scene->settings.height;
  if (a.width) scene->settings.width = *a.width;
  if (a.height) scene->settings.height = *a.height;
  if (a.width && !a.height && sceneW > 0 && sceneH > 0)
    scene->settings.height = std::max(1, int(std::lround(double(*a.width) * sceneH / sceneW)));
  if (a.height && !a.width && sceneW > 0 && sceneH > 0)
    scene->settings.width = std::max(1, int(std::lround(double(*a.height) * sceneW / sceneH)));
  if (a.spp) scene->settings.spp = *a.spp;
  hf::RenderOptions opt;
  opt.width = scene->settings.width;
  opt.height = scene->settings.height;
  opt.spp = scene->settings.spp;
  opt.seed = a.seed.value_or(0);
  opt.threads = a.threads.value_or(0);
  if (opt.width <= 0 || opt.height <= 0 || opt.spp <= 0)
    hf::fail(scenePath + ": image size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) + " and " +
             std::to_string(opt.spp) + " spp must be positive");

  for (const auto& n : notes)
    if (!a.quiet) std::cerr << kProgram << ": note: " << n << "\n";

  if (a.quiet) hf::setTextureMemoryLog(nullptr);  // texture memory lines are part of the log

  hf::cli::RenderJob job;
  job.program = kProgram;
  job.scenePath = scenePath;
  {
    std::optional<std::string> text = readVirtual(scenePath);
    if (!text) {
      std::ifstream f(scenePath, std::ios::binary);
      std::stringstream ss;
      ss << f.rdbuf();
      text = ss.str();
    }
    job.sceneHash = hf::cli::hash64(*text);
  }
  job.out = out;
  job.channels = channels;
  job.gamma = a.gamma;
  job.quiet = a.quiet;
  job.samples = {0, uint32_t(opt.spp)};
  if (a.sppRange) {
    hf::cli::parseSampleRange(*a.sppRange, job.samples);
    if (a.spp && job.samples.end > uint32_t(*a.spp))
      throw UsageError(a.flag("spp-range") + " " + *a.sppRange + " goes beyond " + a.flag("spp") + " " + std::to_string(*a.spp) +
                       " (the range names samples of the whole render; -spp may be left out)");
    job.sampleRange = true;
    if (ext != ".exr" && !a.quiet)
      std::cerr << kProgram << ": note: --spp-range with a " << ext
                << " output: only EXR outputs carry the exact sums that `merge` needs\n";
  }
  job.timeLimit = a.timeLimit.value_or(0);
  job.checkpoint = a.checkpoint.value_or(0);
  job.maxMemory = a.maxMemory.value_or(0);
  job.start = t0;
  job.loadSeconds = loadSeconds;
  return hf::cli::runRender(*scene, *integrator, opt, job);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    // Sub-command: argv[1] names a registered command.
    if (argc >= 2 && hf::CommandRegistry::instance().has(argv[1])) {
      auto cmd = hf::CommandRegistry::instance().create("command", argv[1], hf::SourceLoc{});
      return cmd->run(argc - 1, argv + 1);
    }
    Args a = parseArgs(argc, argv);
    if (a.help) {
      printUsage(std::cout);
      return 0;
    }
    if (a.version) {
#if defined(__clang__)
      const char* compiler = "clang " __clang_version__;
#else
      const char* compiler = "g++ " __VERSION__;
#endif
      std::cout << kProgram << " " << HF_VERSION << " (" << compiler << ", "
                << (sizeof(void*) * 8) << "-bit; coefficient kernels: " << hf::fourier::kernelSummary() << ")\n";
      return 0;
    }
    if (a.listPlugins) {
      listPlugins(std::cout);
      return 0;
    }
    if (a.cpuFeatures) {
      std::cout << hf::fourier::cpuFeatureReport();
      std::cout << "exact sums    " << hf::addFixedLevel()
                << " (the film's 128-bit fixed-point sums, hydra_core/base/exact_sum.h; HF_SIMD caps it alike)\n";
      return 0;
    }
    return render(a);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\nRun '%s --help' for the options.\n", kProgram, e.what(), kProgram);
    return 2;
  } catch (const hf::Error& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory (an allocation failed; the memory estimate made before rendering "
                 "did not foresee it)\n", kProgram);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", kProgram, e.what());
    return 1;
  }
}
