// The render command line parsed by the option table (render_options.h).
#include "tools/render_options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "hydra_core/base/error.h"
#include "tools/resource_estimate.h"
#include "tools/render_output.h"

namespace fs = std::filesystem;

namespace hf::cli {
namespace {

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

float parseGamma(const std::string& flag, const std::string& g) {
  if (g == "srgb" || g == "sRGB") return 0;
  char* end = nullptr;
  float x = std::strtof(g.c_str(), &end);
  if (g.empty() || *end != '\0' || !(x > 0.0f) || !std::isfinite(x))
    throw UsageError("option " + flag + " expects 'srgb' or a positive number (e.g. 2.2), got '" + g + "'");
  return x;
}

std::string undashed(const std::string& spelling) { return spelling.substr(spelling.find_first_not_of('-')); }

// The option that `name` (as typed, without its dashes) spells, or nullptr.
const RenderOption* findOption(const std::string& name) {
  for (const RenderOption& o : renderOptions()) {
    if (o.value == OptionValue::Define) continue;  // -D has a syntax of its own
    for (const std::string& s : o.spellings) {
      std::string n = undashed(s);
      if (name == n) return &o;
      if (n.find('-') != std::string::npos) {
        std::string underscored = n;
        for (char& c : underscored)
          if (c == '-') c = '_';
        if (name == underscored) return &o;
      }
    }
  }
  return nullptr;
}

// Stores `value` (already checked) into the setting the option fills.
template <class T>
void store(RenderArgs& a, const RenderOption& o, T value) {
  std::visit(
      [&](auto member) {
        using M = std::remove_reference_t<decltype(a.*member)>;
        if constexpr (std::is_assignable_v<M&, T>) a.*member = value;
        else throw std::logic_error("render option table: " + o.label() + " fills a setting of another type");
      },
      o.target);
}

void setOption(RenderArgs& a, const RenderOption& o, const std::string& flag, const std::string& v) {
  switch (o.value) {
    case OptionValue::None:
      store(a, o, true);
      break;
    case OptionValue::Text:
      store(a, o, v);
      break;
    case OptionValue::Integer: {
      long long x = parseInteger(flag, v, o.lo, o.hi);
      if (std::holds_alternative<std::optional<uint64_t> RenderArgs::*>(o.target)) store(a, o, uint64_t(x));
      else store(a, o, int(x));
      break;
    }
    case OptionValue::Seconds:
      store(a, o, parseSeconds(flag, v));
      break;
    case OptionValue::Bytes: {
      uint64_t b = 0;
      if (!parseBytes(v, b))
        throw UsageError("option " + flag + " expects a size such as 8G, 512M or 1000000 (bytes), got '" + v + "'");
      store(a, o, b);
      break;
    }
    case OptionValue::SampleRange: {
      SampleRange sr;
      if (!parseSampleRange(v, sr))
        throw UsageError("option " + flag + " expects A:B with 0 <= A < B <= 16777216 (samples A..B-1), got '" + v +
                         "'");
      store(a, o, std::optional<std::string>(v));
      break;
    }
    case OptionValue::Gamma:
      store(a, o, parseGamma(flag, v));
      break;
    case OptionValue::Define:
      break;  // parseRenderArgs reads -D itself
  }
}

}  // namespace

RenderArgs parseRenderArgs(int argc, char** argv, const std::vector<std::string>& commands) {
  RenderArgs a;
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
      if (eq == std::string::npos || eq == 0) throw UsageError("-D expects name=value, got '" + kv + "'");
      a.defines.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
      continue;
    }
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
    const RenderOption* o = findOption(name);
    if (!o) throw UsageError("unknown option '" + arg + "'");
    a.spelled[o->name()] = flag;
    if (o->value == OptionValue::None) {
      if (hasInline) throw UsageError("option " + flag + " takes no value");
      setOption(a, *o, flag, "");
    } else {
      setOption(a, *o, flag, hasInline ? inlineValue : value(flag));
    }
  }
  if (!positional.empty()) {
    // `hydra-fourier scene.xml` is accepted as `-in scene.xml`.
    if (positional.size() > 1 || !a.in.empty())
      throw UsageError("unexpected argument '" + positional.back() + "' (sub-commands are: " + joinNames(commands) +
                       ")");
    if (positional[0] == "help") {
      a.help = true;
    } else {
      std::error_code ec;
      // A bare word that is no file and has no extension is most likely a mistyped sub-command.
      if (fs::path(positional[0]).extension().empty() && !fs::exists(positional[0], ec))
        throw UsageError("unknown command '" + positional[0] + "'; commands are: " + joinNames(commands));
      a.in = positional[0];
    }
  }
  return a;
}

void printRenderOptions(std::ostream& os) {
  constexpr size_t kColumn = 21;  // where the help text starts, after the two-space indent
  for (const RenderOption& o : renderOptions()) {
    std::string labels = o.label();
    for (size_t k = 1; k < o.spellings.size(); ++k) labels += ", " + o.spellings[k];
    os << "  " << labels << std::string(labels.size() < kColumn ? kColumn - labels.size() : 1, ' ');
    for (char c : o.help) {
      if (c == '\n') os << "\n" << std::string(kColumn + 2, ' ');
      else os << c;
    }
    os << "\n";
  }
}

}  // namespace hf::cli
