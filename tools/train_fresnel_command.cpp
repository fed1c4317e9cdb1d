// hydra-fourier train-fresnel --scene FILE.xml --material NAME --out NET.hfnn [options]
// Trains a neural Fresnel network (materials/neural_fresnel_train.h, docs/neural-fresnel.md) for
// one thin_film or rough_conductor material of a Hydra scene: the stack (media, layers,
// transparency; a conductor's η/k) is read from the material, the reachable thickness range and
// film index are the default input ranges. The scene's <fresnel type="neural"/> elements are read
// as type="exact" for this (the network being trained may not exist yet). Writes the weights file
// (written to a temporary file and renamed when complete), optionally the loss curve as CSV and a
// PNG plot (scripts/plot_fresnel_loss.py, found like data/ in data_dir.h; /usr/bin/python3 + matplotlib). Exit status 0 done, 1 error, 2 bad command line.
#include <sys/wait.h>
#include <tbb/global_control.h>

#include <cctype>
#include <cmath>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hydra_core/base/error.h"
#include "scene_io/hydra/hydra_loader.h"
#include "tools/args.h"
#include "tools/command.h"
#include "tools/data_dir.h"
#include "materials/neural_fresnel.h"
#include "materials/neural_fresnel_train.h"

namespace hf {
namespace {

const char* kUsage =
    "usage: hydra-fourier train-fresnel --scene FILE.xml --material NAME -out NET.hfnn [options]\n"
    "  Trains a sine-activated MLP (SIREN) that maps (cos theta [, top-layer thickness nm, top-layer eta])\n"
    "  to the M+1 Fourier coefficients (convention P) of the material's Fresnel reflectance (and, for a\n"
    "  transparent thin film, transmittance from both sides), from the exact model (Airy / complex\n"
    "  Fresnel on the 1 nm grid, projected like the coefficient tables). The material (thin_film or\n"
    "  rough_conductor) then uses it with <fresnel type=\"neural\" loc=\"NET.hfnn\"/>.\n"
    "options (default):\n"
    "  -scn_dir DIR            base folder of the scene's relative paths\n"
    "  --coefficients N        M+1 outputs per block, 1..64 (12)\n"
    "  --hidden W,W            hidden layer widths, 1..8 layers of 1..128 (32,32)\n"
    "  --thickness MIN:MAX     top-layer thickness range in nm (thin film; default: what the material reaches)\n"
    "  --film-eta MIN:MAX      top-layer index range (thin film; default: the material's index)\n"
    "  --samples N             training samples (16384); --held-out N: held-out samples (2048)\n"
    "  --steps N               Adam steps (20000); --batch N: mini-batch (256)\n"
    "  --lr X, --lr-end X      learning rate, decaying exponentially (2e-3 to 2e-5)\n"
    "  --omega-first X, --omega-hidden X   SIREN frequencies (6, 30)\n"
    "  --seed S                seed of the data and the initialisation (1); same seed, same file\n"
    "  --threads N             worker threads (all cores); the result does not depend on it\n"
    "  --log-every N           held-out evaluation every N steps (250)\n"
    "  --loss-csv FILE         the loss curve (step, lr, train_rms, heldout_rms, heldout_max, seconds)\n"
    "  --plot FILE.png         the loss curve as a plot (needs /usr/bin/python3 with matplotlib)\n"
    "  --quiet                 no progress lines\n";

// A shell word: `s` in single quotes.
std::string shellQuoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// scripts/plot_fresnel_loss.py LOSS.csv OUT.png TITLE; its output is shown only when it fails.
void plotLoss(const std::string& csv, const std::string& png, const std::string& title) {
  const std::string cmd = "/usr/bin/python3 " + shellQuoted(findScript("plot_fresnel_loss.py")) + " " +
                          shellQuoted(csv) + " " + shellQuoted(png) + " " + shellQuoted(title) + " 2>&1";
  std::string output;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) fail("plot failed: cannot run /usr/bin/python3");
  char buf[512];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) output.append(buf, n);
  const int rc = pclose(p);
  if (rc != 0) {
    std::fputs(output.c_str(), stderr);
    fail("plot failed (needs /usr/bin/python3 with matplotlib): exit status " +
         std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : rc));
  }
}

bool parseRange(const std::string& s, double& lo, double& hi) {
  const size_t c = s.find(':');
  char* e1 = nullptr;
  char* e2 = nullptr;
  if (c == std::string::npos) {
    lo = hi = std::strtod(s.c_str(), &e1);
    return !s.empty() && *e1 == 0 && std::isfinite(lo);
  }
  const std::string a = s.substr(0, c), b = s.substr(c + 1);
  lo = std::strtod(a.c_str(), &e1);
  hi = std::strtod(b.c_str(), &e2);
  return !a.empty() && !b.empty() && *e1 == 0 && *e2 == 0 && std::isfinite(lo) && std::isfinite(hi) && hi >= lo;
}

// Reads <fresnel ... type="neural" loc="..." ...> as <fresnel type="exact" ...> (the same line
// structure, so messages keep their line numbers).
std::string neuralAsExact(const std::string& text) {
  static const std::regex element(R"(<fresnel\b[^>]*>)");
  static const std::regex neural(R"(type\s*=\s*(["'])neural\1)");
  static const std::regex loc(R"(\sloc\s*=\s*(["'])[^"']*\1)");
  std::string out;
  auto begin = std::sregex_iterator(text.begin(), text.end(), element);
  size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    out.append(text, last, size_t(it->position()) - last);
    std::string e = it->str();
    if (std::regex_search(e, neural)) e = std::regex_replace(std::regex_replace(e, neural, "type=\"exact\""), loc, "");
    out += e;
    last = size_t(it->position() + it->length());
  }
  out.append(text, last, std::string::npos);
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("cannot open '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void writeAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) fail("cannot write '" + tmp + "'");
    f.write(bytes.data(), std::streamsize(bytes.size()));
    if (!f) fail("cannot write '" + tmp + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    fail("cannot rename '" + tmp + "' to '" + path + "'");
  }
}

class TrainFresnelCommand : public Command {
 public:
  int run(int argc, char** argv) override {
    std::string scenePath, material, out, lossCsv, plot, sceneDir;
    std::string thickness, filmEta;
    NeuralFresnelTrainOptions o;
    int threads = 0;
    bool quiet = false;
    std::string cmdline = "hydra-fourier";
    for (int i = 0; i < argc; ++i) cmdline += std::string(" ") + argv[i];
    auto intArg = [](const char* v, int lo, int hi, int& dst) {
      char* e = nullptr;
      long x = std::strtol(v, &e, 10);
      if (!*v || *e || x < lo || x > hi) return false;
      dst = int(x);
      return true;
    };
    auto numArg = [](const char* v, double& dst) {
      char* e = nullptr;
      double x = std::strtod(v, &e);
      if (!*v || *e || !std::isfinite(x)) return false;
      dst = x;
      return true;
    };
    using Values = cli::CommandArgs::Values;
    cli::CommandArgs args("train-fresnel", kUsage);
    // Every option with a value may be written --name=value too; a bad value is "bad value 'V' for --name".
    auto valued = [&](std::vector<std::string> names, std::function<bool(const std::string&)> read) {
      std::vector<std::string> all = names;
      for (const std::string& n : names)
        if (n.rfind("--", 0) == 0) all.push_back(n + "=");
      args.option(all, 1, [read](const std::string& flag, const Values& v) {
        return read(v[0]) ? std::string() : "bad value '" + v[0] + "' for " + flag;
      });
    };
    auto textArg = [&](std::vector<std::string> names, std::string& dst) {
      valued(std::move(names), [&dst](const std::string& v) {
        dst = v;
        return true;
      });
    };
    auto intOption = [&](const char* name, int lo, int hi, int& dst) {
      valued({name}, [=, &dst](const std::string& v) { return intArg(v.c_str(), lo, hi, dst); });
    };
    auto positiveOption = [&](const char* name, double& dst) {
      valued({name}, [=, &dst](const std::string& v) { return numArg(v.c_str(), dst) && dst > 0; });
    };
    args.flag({"--quiet"}, quiet);
    textArg({"--scene"}, scenePath);
    textArg({"--material"}, material);
    textArg({"-out", "--out"}, out);
    textArg({"-scn_dir", "--scn_dir"}, sceneDir);
    textArg({"--loss-csv"}, lossCsv);
    textArg({"--plot"}, plot);
    textArg({"--thickness"}, thickness);
    textArg({"--film-eta"}, filmEta);
    intOption("--coefficients", 1, fourier::kMaxCoeffs, o.coefficients);
    intOption("--samples", 1, 1 << 24, o.samples);
    intOption("--held-out", 1, 1 << 24, o.heldOut);
    intOption("--steps", 1, 1 << 30, o.steps);
    intOption("--batch", 1, 1 << 20, o.batch);
    intOption("--threads", 1, 1024, threads);
    intOption("--log-every", 1, 1 << 30, o.logEvery);
    positiveOption("--lr", o.lr);
    positiveOption("--lr-end", o.lrEnd);
    positiveOption("--omega-first", o.omegaFirst);
    positiveOption("--omega-hidden", o.omegaHidden);
    valued({"--seed"}, [&](const std::string& v) {
      char* e = nullptr;
      o.seed = std::strtoull(v.c_str(), &e, 10);
      return !v.empty() && !*e;
    });
    valued({"--hidden"}, [&](const std::string& v) {
      o.hidden.clear();
      std::stringstream ss(v);
      std::string w;
      bool ok = true;
      while (ok && std::getline(ss, w, ',')) {
        int h = 0;
        ok = intArg(w.c_str(), 1, 128, h);
        o.hidden.push_back(h);
      }
      return ok && !o.hidden.empty() && o.hidden.size() <= 8;
    });
    args.unknownOption([](const std::string& a) { return "unknown option '" + a.substr(0, a.find('=')) + "'"; })
        .missingValue([](const std::string& a) { return "option '" + a + "' needs a value"; })
        .extraArgument([](const std::string& a) { return "unknown option '" + a + "'"; });
    if (auto status = args.parse(argc, argv)) return *status;
    if (scenePath.empty() || material.empty() || out.empty()) return args.usageError("--scene, --material and --out are required");
    o.command = cmdline;

    try {
      std::unique_ptr<tbb::global_control> gc;
      if (threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
      LoadOptions lo;
      lo.sceneDir = sceneDir;
      const std::string text = neuralAsExact(slurp(scenePath));
      lo.readFile = [&](const std::string& p) -> std::optional<std::string> {
        if (p == scenePath) return text;
        return std::nullopt;
      };
      auto scene = loadHydraScene(scenePath, lo);
      const NeuralFresnelSource* src = nullptr;
      std::string type;
      for (size_t m = 0; m < scene->materials.size(); ++m)
        if (m < scene->materialNames.size() && scene->materialNames[m] == material) {
          src = dynamic_cast<const NeuralFresnelSource*>(scene->materials[m].get());
          type = scene->materials[m]->typeName();
          if (!src) fail(scenePath + ": material '" + material + "' is a " + type +
                         "; neural Fresnel networks exist for thin_film and rough_conductor");
        }
      if (!src) {
        std::string names;
        for (const auto& n : scene->materialNames) names += (names.empty() ? "" : ", ") + n;
        fail(scenePath + ": no material named '" + material + "' among the materials the scene uses (" + names + ")");
      }
      NeuralFresnelStack stack = src->neuralFresnelStack();
      if (stack.kind == NeuralFresnelStack::Kind::ThinFilm) {
        if (stack.layerCount() < 1) fail(scenePath + ": thin_film '" + material + "' has no layer: nothing to train");
        o.dMin = stack.dMin;
        o.dMax = stack.dMax;
        o.etaMin = o.etaMax = stack.eta;
        if (!thickness.empty() && !parseRange(thickness, o.dMin, o.dMax)) return args.usageError("bad --thickness '" + thickness + "'");
        if (!filmEta.empty() && !parseRange(filmEta, o.etaMin, o.etaMax)) return args.usageError("bad --film-eta '" + filmEta + "'");
        if (o.dMin > stack.dMin || o.dMax < stack.dMax || o.etaMin > stack.eta || o.etaMax < stack.eta)
          std::fprintf(stderr,
                       "train-fresnel: warning: the ranges (thickness %g..%g nm, eta %g..%g) do not cover what the "
                       "material reaches (%g..%g nm, eta %g): the scene will refuse this network\n",
                       o.dMin, o.dMax, o.etaMin, o.etaMax, stack.dMin, stack.dMax, stack.eta);
        if (!stack.etaConstant)
          std::fprintf(stderr, "train-fresnel: warning: the top layer's eta is a spectrum; the network takes one "
                               "real index (the scene will refuse this network)\n");
      } else if (!thickness.empty() || !filmEta.empty()) {
        return args.usageError("--thickness and --film-eta are for thin films; '" + material + "' is a " + type);
      }
      if (!quiet) {
        std::printf("train-fresnel: %s '%s': %s, %d block(s) x %d coefficients, hidden", type.c_str(), material.c_str(),
                    stack.kind == NeuralFresnelStack::Kind::ThinFilm
                        ? (stack.transparent ? "transparent thin film" : "thin film")
                        : "conductor",
                    stack.blocks(), o.coefficients);
        for (int h : o.hidden) std::printf(" %d", h);
        if (stack.kind == NeuralFresnelStack::Kind::ThinFilm)
          std::printf("; thickness %g..%g nm, eta %g..%g", o.dMin, o.dMax, o.etaMin, o.etaMax);
        std::printf("\n  %d training + %d held-out samples, %d steps of %d, seed %llu\n", o.samples, o.heldOut,
                    o.steps, o.batch, (unsigned long long)o.seed);
        std::fflush(stdout);
      }
      auto progress = [&](const NeuralFresnelLossPoint& p) {
        if (quiet) return;
        std::printf("  step %7d  lr %.2e  train %.3e  held-out %.3e (max %.3e)  %6.1f s\n", p.step, p.lr, p.trainRms,
                    p.heldOutRms, p.heldOutMax, p.seconds);
        std::fflush(stdout);
      };
      NeuralFresnelTrainResult r = trainNeuralFresnel(stack, o, progress);
      writeAtomically(out, r.network.toBytes());
      if (!lossCsv.empty() || !plot.empty()) {
        const std::string csv = lossCsv.empty() ? plot + ".tmp.csv" : lossCsv;
        std::ostringstream ss;
        ss << "step,lr,train_rms,heldout_rms,heldout_max,seconds\n";
        char b[256];
        for (const auto& p : r.curve) {
          std::snprintf(b, sizeof b, "%d,%.6e,%.6e,%.6e,%.6e,%.3f\n", p.step, p.lr, p.trainRms, p.heldOutRms,
                        p.heldOutMax, p.seconds);
          ss << b;
        }
        writeAtomically(csv, ss.str());
        if (!plot.empty()) {
          std::string title = type + " '" + material + "': " + r.network.describe();
          for (char& c : title)
            if (!(std::isalnum((unsigned char)c) || std::strchr(" ._:,()/+=-'>x", c))) c = '_';
          for (size_t q = title.find('\''); q != std::string::npos; q = title.find('\'')) title[q] = '"';
          try {
            plotLoss(csv, plot, title);
          } catch (...) {
            if (lossCsv.empty()) std::remove(csv.c_str());
            throw;
          }
          if (lossCsv.empty()) std::remove(csv.c_str());
        }
      }
      NeuralFresnelDataset held = makeNeuralFresnelDataset(stack, o, size_t(o.heldOut), 1);
      NeuralFresnelErrors e = evaluateNeuralFresnel(r.network, held);
      std::printf("train-fresnel: wrote %s: %s\n", out.c_str(), r.network.describe().c_str());
      std::printf("  reference data %.1f s, training %.1f s; held-out spectral RMS error %.3e (max %.3e); per block",
                  r.dataSeconds, r.trainSeconds, e.rms, e.max);
      static const char* kBlock[4] = {"R_ext", "T_ext", "R_int", "T_int"};
      for (size_t b = 0; b < e.blockRms.size(); ++b)
        std::printf(" %s %.3e", stack.kind == NeuralFresnelStack::Kind::Conductor ? "F" : kBlock[b], e.blockRms[b]);
      std::printf("\n");
      if (!plot.empty()) std::printf("  loss curve: %s\n", plot.c_str());
      if (!lossCsv.empty()) std::printf("  loss CSV: %s\n", lossCsv.c_str());
    } catch (const Error& e) {
      std::fprintf(stderr, "hydra-fourier: %s\n", e.what());
      return 1;
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "train-fresnel: %s\n", e.what());
      return 2;
    }
    return 0;
  }
};

}  // namespace

HF_REGISTER_COMMAND(TrainFresnelCommand, "train-fresnel",
                    "train a neural Fresnel network (SIREN MLP -> M+1 coefficients) for a thin_film / rough_conductor");

}  // namespace hf
