// hydra-fourier: the command-line renderer. docs/cli.md documents every flag; the options are one
// table (render_options.h) that drives the parser and --help.
//
//   hydra-fourier                                  render the embedded Cornell box -> ./hydra_fourier_default.png
//   hydra-fourier -in scene.xml -out img.exr [-spp N] [-width W -height H] [-integrator NAME] [-D k=v]...
//   hydra-fourier COMMAND args...                  a registered sub-command (validate, compare, ...)
//   hydra-fourier --list-plugins | --help
//
// HydraCore3 command lines work unchanged (-in -out -spp -width -height -scn_dir -integrator mispt
// --spectral -gamma -channels -cam_id). Exit status: 0 success, 1 error (scene, parameter, I/O; the
// message is "hydra-fourier: file:line: what is wrong" and no output file is written), 2 bad command line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include "hydra_core/base/error.h"
#include "hydra_core/base/exact_sum.h"
#include "hydra_core/base/phase_times.h"
#include "scene_io/hydra/render_settings_file.h"
#include "hydra_core/shading/spectral_texture.h"
#include "hydra_core/film/image.h"
#include "hydra_core/render/integrator.h"
#include "scene_io/image/output_files.h"
#include "hydra_core/shading/light.h"
#include "hydra_core/shading/material.h"
#include "hydra_core/render/scene.h"
#include "hydra_fourier/simd.h"
#include "tools/command.h"
#include "tools/embedded_scene.h"
#include "tools/render_driver.h"
#include "tools/render_options.h"
#include "tools/scene_file.h"

namespace fs = std::filesystem;

namespace {

constexpr const char* kProgram = "hydra-fourier";
using hf::cli::kDefaultOutput;
// HydraCore3's -integrator values; for us they are the `mode` parameter of the path integrators.
const std::vector<std::string> kHydraModes = {"naivept", "shadowpt", "mispt"};

using hf::cli::UsageError;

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
     << "Render options (one or two leading dashes; HydraCore3 command lines work unchanged):\n";
  hf::cli::printRenderOptions(os);
  os << "\n"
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

// Seconds this process ran before now (the kernel's start time in /proc/self/stat, in clock ticks
// since boot): before render() it is mostly the dynamic loader mapping and relocating the shared
// libraries. 0 when unknown.
double processAgeSeconds() {
  std::ifstream f("/proc/self/stat");
  const std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t paren = stat.rfind(')');  // the command name in parentheses may hold spaces
  if (paren == std::string::npos) return 0;
  std::istringstream in(stat.substr(paren + 1));
  std::string field;
  for (int i = 3; i < 22; ++i) in >> field;  // fields 3 (state) .. 21
  unsigned long long startTicks = 0;
  timespec now{};
  const long hz = ::sysconf(_SC_CLK_TCK);
  if (!(in >> startTicks) || hz <= 0 || ::clock_gettime(CLOCK_BOOTTIME, &now) != 0) return 0;
  const double age = double(now.tv_sec) + 1e-9 * double(now.tv_nsec) - double(startTicks) / double(hz);
  return age > 0 ? age : 0;
}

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

int render(const hf::cli::RenderArgs& a) {
  using clock = std::chrono::steady_clock;
  // The summary's wall time is the process's: its startup before this point, then the phases that
  // the PhaseScopes here, in the render driver, the loaders and the integrators record
  // (hydra_core/base/phase_times.h).
  const auto t0 = clock::now();
  const double startup = processAgeSeconds();  // counted in the wall time as the "startup" phase
  hf::PhaseTimes::global().reset();
  hf::PhaseTimes::global().add("startup", startup);
  if (!a.quiet) {
    // Progress lines of long phases, to a duplicate of stderr: the image readers point fd 2 at
    // /dev/null while a decoder runs (QuietStderr, scene_io/image/image_files.h).
    const int fd = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 0);
    hf::PhaseTimes::setProgressSink([fd](const std::string& l) {
      const std::string line = std::string(kProgram) + ": " + l + "\n";
      if (fd < 0 || ::write(fd, line.data(), line.size()) != ssize_t(line.size())) std::cerr << line;
    });
  }
  // Parsing, scene building, the integrator: until the render driver starts.
  std::optional<hf::PhaseScope> loadPhase(std::in_place, "load");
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
  const bool gltf = !builtin && hf::cli::isGltfScene(scenePath);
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

  hf::cli::SceneFileOptions so;
  so.hydra.sceneDir = a.scnDir;
  if (builtin && so.hydra.sceneDir.empty()) so.hydra.sceneDir = "<embedded>/cornell";
  so.hydra.strict = a.strict;
  if (a.camId) so.gltf.cameraIndex = *a.camId;
  so.gltf.camera = a.camera;
  so.gltf.defaultLight = !a.noDefaultLight;
  so.gltf.strict = a.strict;
  if (!a.quiet) so.note = [](const std::string& n) { std::cerr << kProgram << ": " << n << "\n"; };
  std::unique_ptr<hf::Scene> scene = hf::cli::loadSceneFile(scenePath, so);
  if (!a.settings.empty())
    for (const hf::Warning& w : hf::applyRenderSettingsFile(a.settings, scene->settings, scene->integrator, a.strict))
      scene->warnings.push_back(w);
  // Warnings are part of the result, printed even with --quiet.
  for (const std::string& w : hf::summarizeWarnings(scene->warnings)) std::cerr << kProgram << ": " << w << "\n";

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
    std::optional<std::string> text = hf::cli::readEmbedded(scenePath);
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
  job.startupSeconds = startup;
  loadPhase.reset();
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
    hf::cli::RenderArgs a = hf::cli::parseRenderArgs(argc, argv, hf::CommandRegistry::instance().names());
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
