// -settings FILE: see render_settings_file.h.
#include "render_settings_file.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace hf {

void applyRenderSettingsFile(const std::string& path, RenderSettings& s, IntegratorSpec& spec) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("cannot open settings file '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string bytes = ss.str();
  std::vector<size_t> lines{0};
  for (size_t i = 0; i < bytes.size(); ++i)
    if (bytes[i] == '\n') lines.push_back(i + 1);
  auto loc = [&](ptrdiff_t off) {
    int line = off < 0 ? 0 : int(std::upper_bound(lines.begin(), lines.end(), size_t(off)) - lines.begin());
    return SourceLoc{path, line};
  };
  pugi::xml_document doc;
  pugi::xml_parse_result r = doc.load_buffer(bytes.data(), bytes.size());
  if (!r) fail(loc(r.offset), std::string("malformed XML: ") + r.description());
  pugi::xml_node rs = doc.child("render_settings");
  if (!rs) rs = doc.child("render_lib").child("render_settings");
  if (!rs) fail(SourceLoc{path, 0}, "no <render_settings> element (at the top or inside <render_lib>)");
  const std::vector<std::string> valid = {"width", "height", "trace_depth", "diff_trace_depth", "maxRaysPerPixel", "integrator"};
  auto text = [](pugi::xml_node n) {
    std::string v = n.attribute("val") ? n.attribute("val").value() : n.child_value();
    v.erase(0, v.find_first_not_of(" \t\r\n"));
    v.erase(v.find_last_not_of(" \t\r\n") + 1);
    return v;
  };
  for (pugi::xml_node n : rs.children()) {
    if (n.type() != pugi::node_element) continue;
    const std::string name = n.name();
    if (std::find(valid.begin(), valid.end(), name) == valid.end())
      fail(loc(n.offset_debug()), "unknown render setting <" + name + ">; valid ones: " + joinNames(valid));
    if (name == "integrator") {
      spec = IntegratorSpec{};
      spec.loc = loc(n.offset_debug());
      std::string t = n.attribute("type").value();
      if (!t.empty()) spec.type = t;
      for (pugi::xml_node p : n.children()) {
        if (p.type() != pugi::node_element) continue;
        if (spec.params.has(p.name())) fail(loc(p.offset_debug()), std::string("integrator parameter '") + p.name() + "' given twice");
        spec.params.set(p.name(), text(p), loc(p.offset_debug()));
      }
      continue;
    }
    const std::string v = text(n);
    char* end = nullptr;
    errno = 0;
    long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno == ERANGE || x < 0 || x > (1 << 24))
      fail(loc(n.offset_debug()), "<" + name + "> must be a non-negative integer, got '" + v + "'");
    if (name == "width") s.width = int(x);
    else if (name == "height") s.height = int(x);
    else if (name == "trace_depth") s.traceDepth = x == 0 ? 6 : int(x);
    else if (name == "diff_trace_depth") s.diffTraceDepth = int(x);
    else if (name == "maxRaysPerPixel") s.spp = int(x);
    if ((name == "width" || name == "height" || name == "maxRaysPerPixel") && x == 0)
      fail(loc(n.offset_debug()), "<" + name + "> must be positive");
  }
}

}  // namespace hf
