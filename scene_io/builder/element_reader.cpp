// The strict reader of one material or light element: what it read, what is left over (builder.h).
#include "scene_io/builder/builder.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <unistd.h>

namespace hf::scene_builder {

ParamNodeView ElementReader::find(const std::string& path) const {
  ParamNodeView n = root_;
  if (path.empty()) return n;
  size_t s = 0;
  while (s <= path.size()) {
    size_t e = path.find('/', s);
    if (e == std::string::npos) e = path.size();
    // A segment "name[k]" is the k-th (0-based) child element called name (repeated elements such
    // as thin_film's <layers><layer/><layer/></layers>); plain "name" is the first one.
    std::string seg = path.substr(s, e - s);
    size_t br = seg.find('[');
    if (br != std::string::npos && seg.back() == ']') {
      int k = std::atoi(seg.c_str() + br + 1);
      std::string nm = seg.substr(0, br);
      n = n.child(nm, k);
    } else {
      n = n.child(seg.c_str());
    }
    if (!n) return n;
    s = e + 1;
  }
  return n;
}

void ElementReader::markUsed(ParamNodeView n) {
  for (; n && n != root_; n = n.parent()) used_.insert(n.key());
}
void ElementReader::markSubtree(ParamNodeView n) {
  used_.insert(n.key());
  for (auto c : n.children()) markSubtree(c);
}

SourceLoc ElementReader::locOf(const std::string& path) const {
  ParamNodeView n = find(path);
  return L_.x.loc(n ? n : root_);
}

std::vector<float> ElementReader::values(ParamNodeView n, const std::string& path) {
  ParamAttrView v = n.attribute("val");
  readAttrs_[n.key()].insert("val");
  valueNodes_.insert(n.key());
  // No value at all, but an attribute that is a near miss of 'val' (<reflectance vall="0.8"/>): an
  // error, since the value would otherwise silently be the default.
  if (!v && isBlank(n.text()) && !n.child("spectrum") && !n.child("texture"))
    for (ParamAttrView a : n.attributes())
      if (nearestName(a.name(), std::vector<std::string>{"val"}) == "val")
        fail(L_.x.loc(n), "'" + path + "' has no value: attribute '" + a.name() + "' is not read (did you mean 'val'?)");
  const char* s = v ? v.value() : n.text();
  return toFloats(s, L_.x.loc(n), "'" + path + "'");
}

float ElementReader::readFloat(const std::string& path, float def) {
  read_.push_back(path);
  ParamNodeView n = find(path);
  if (!n) return def;
  markUsed(n);
  auto v = values(n, path);
  if (v.empty()) return def;
  if (v.size() != 1)
    fail(L_.x.loc(n), "'" + path + "' must be one number, got " + std::to_string(v.size()));
  return v[0];
}

Vec3 ElementReader::readVec3(const std::string& path, const Vec3& def) {
  read_.push_back(path);
  ParamNodeView n = find(path);
  if (!n) return def;
  markUsed(n);
  auto v = values(n, path);
  if (v.empty()) return def;
  if (v.size() == 1) return Vec3(v[0]);
  if (v.size() == 3 || v.size() == 4) return {v[0], v[1], v[2]};
  fail(L_.x.loc(n), "'" + path + "' must be 1 or 3 numbers, got " + std::to_string(v.size()));
}

std::string ElementReader::readAttr(const std::string& path, const std::string& attr, const std::string& def) {
  read_.push_back(path.empty() ? "@" + attr : path + "@" + attr);
  ParamNodeView n = find(path);
  if (!n) return def;
  markUsed(n);
  if (n != root_) attrStyle_.insert(n.key());
  readAttrs_[n.key()].insert(attr);
  ParamAttrView a = n.attribute(attr.c_str());
  return a ? std::string(a.value()) : def;
}

TextureRef ElementReader::textureRef(ParamNodeView t, float gammaOverride) {
  SourceLoc loc = L_.x.loc(t);
  // Every attribute of a texref is read: a misspelt one is an error, not a silent default.
  static const std::vector<std::string> kTexrefAttributes = {"id",          "type",        "matrix",
                                                             "addressing_mode_u", "addressing_mode_v",
                                                             "input_gamma", "input_alpha", "filter"};
  for (ParamAttrView a : t.attributes())
    if (std::find(kTexrefAttributes.begin(), kTexrefAttributes.end(), a.name()) == kTexrefAttributes.end())
      fail(loc, "unknown attribute '" + std::string(a.name()) + "' of <texture>; it reads: " + joinNames(kTexrefAttributes));
  TextureRef r;
  int id = L_.intAttr(t, "id", " (a texture id of textures_lib)");
  if (L_.textureEntry(id, loc).procedural) return L_.proceduralRef(id, t);
  if (ParamAttrView g = t.attribute("input_gamma")) r.inputGamma = parseInputGamma(g.value(), loc);
  if (gammaOverride > 0) r.inputGamma = gammaOverride;
  if (gammaOverride < 0 && !t.attribute("input_gamma")) r.inputGamma = 1.0f;  // data maps: linear by default
  r.texture = L_.texture(id, r.inputGamma, loc);
  r.spectral = L_.textures.at(id).spectral;
  if (ParamAttrView m = t.attribute("matrix")) {
    auto v = toFloats(m.value(), loc, "texture matrix");
    if (!r.setMatrix(v))
      fail(loc, "texture matrix must have 16 (row-major 4x4) or 6 numbers, got " + std::to_string(v.size()));
  }
  auto mode = [&](const char* a) {
    const std::string s = t.attribute(a).as_string("wrap");
    AddressMode m;
    if (!parseAddressMode(s, m)) fail(loc, std::string(a) + " must be wrap, clamp or mirror, got '" + s + "'");
    return m;
  };
  r.modeU = mode("addressing_mode_u");
  r.modeV = mode("addressing_mode_v");
  std::string alpha = t.attribute("input_alpha").as_string("alpha");
  if (alpha != "alpha" && alpha != "rgb" && alpha != "luminance" && !alpha.empty())
    fail(loc, "input_alpha must be alpha, rgb or luminance, got '" + alpha + "'");
  r.alphaFromRGB = (alpha == "rgb" || alpha == "luminance");
  // filter (HydraCore2): "point" / "nearest" = the nearest texel; anything else reads bilinearly
  const std::string filter = t.attribute("filter").as_string("bilinear");
  if (filter != "point" && filter != "nearest" && filter != "bilinear" && filter != "linear" && !filter.empty())
    fail(loc, "filter must be point, nearest, bilinear or linear, got '" + filter + "'");
  r.nearest = (filter == "point" || filter == "nearest");
  return r;
}

SpectralParam ElementReader::readSpectral(const std::string& path, const SpectralParam& def, RGBUsage usage) {
  read_.push_back(path);
  ParamNodeView n = find(path);
  if (!n) return def;
  markUsed(n);
  ParamNodeView spec = n.child("spectrum");
  ParamNodeView tex = n.child("texture");
  auto v = values(n, path);
  SpectralParam p;
  if (spec) {
    markSubtree(spec);
    // The spectrum replaces the value (HydraCore3's spectral mode); the val is only the RGB stand-in
    // of RGB-mode renderers and is not used here.
    p = SpectralParam::spectrum(L_.spectrum(L_.intAttr(spec, "id", " (a spectrum id of spectra_lib)"), L_.x.loc(spec)), 1.0f, usage);
  } else if (v.empty() && !tex) {
    return def;
  } else if (!SpectralParam::fromNumbers(v, usage, p)) {
    fail(L_.x.loc(n), "'" + path + "' must be 1, 3 or 4 numbers, got " + std::to_string(v.size()));
  }
  if (tex) {
    markSubtree(tex);
    p.setTexture(textureRef(tex));
  }
  return p;
}

std::shared_ptr<const Texture> ElementReader::readTexture(const std::string& path) {
  TextureRef t;
  return readTextureRef(path, t, 0.0f) ? t.texture : nullptr;
}

bool ElementReader::readTextureRef(const std::string& path, TextureRef& out, float gammaOverride) {
  read_.push_back(path + "/texture");
  ParamNodeView n = find(path);
  if (!n) return false;
  markUsed(n);
  // <texture .../> itself, an element that is itself a texref (HydraCore2's
  // <anisotropy><texture_rot id type="texref"/>), or the <texture> child of a parameter.
  const bool isRef = n.name() == std::string("texture") ||
                     (n.attribute("id") && std::string(n.attribute("type").value()).rfind("texref", 0) == 0);
  ParamNodeView t = isRef ? n : n.child("texture");
  if (!t) return false;
  markSubtree(t);
  out = textureRef(t, gammaOverride);
  return true;
}

void ElementReader::finish(const std::string& what, const std::vector<std::string>& rootAttrs) const {
  // Depth-first: report the first (outermost) unread element.
  std::vector<std::pair<ParamNodeView, std::string>> stack;
  {
    const auto cs = root_.children();
    for (auto c = cs.rbegin(); c != cs.rend(); ++c) stack.push_back({*c, c->name()});
  }
  while (!stack.empty()) {
    auto [n, path] = stack.back();
    stack.pop_back();
    if (!used_.count(n.key())) {
      std::set<std::string> r(read_.begin(), read_.end());
      fail(L_.x.loc(n), "unknown parameter '" + path + "' in " + what + "; it reads: " +
                            (r.empty() ? std::string("(nothing)") : joinNames(r)));
    }
    if (attrStyle_.count(n.key())) {
      const auto& ra = readAttrs_.at(n.key());
      for (auto a : n.attributes())
        if (!ra.count(a.name()))
          fail(L_.x.loc(n), "unknown attribute '" + std::string(a.name()) + "' of <" + path + "> in " + what +
                                "; it reads: " + joinNames(ra));
    }
    const auto cs = n.children();
    for (auto c = cs.rbegin(); c != cs.rend(); ++c) stack.push_back({*c, path + "/" + c->name()});
  }
  // Attributes nothing read: of the root element, and of the value elements.
  auto check = [&](ParamNodeView n, const std::string& elem, std::vector<std::string> known) {
    if (auto it = readAttrs_.find(n.key()); it != readAttrs_.end())
      known.insert(known.end(), it->second.begin(), it->second.end());
    L_.checkAttributes(n, known, {}, elem, " in " + what);
  };
  if (!rootAttrs.empty()) check(root_, root_.name(), rootAttrs);
  std::vector<std::pair<ParamNodeView, std::string>> all;
  for (auto c : root_.children()) all.push_back({c, c.name()});
  for (size_t i = 0; i < all.size(); ++i) {
    auto [n, path] = all[i];
    if (valueNodes_.count(n.key()) && !attrStyle_.count(n.key())) check(n, path, {});
    for (auto c : n.children()) all.push_back({c, path + "/" + c.name()});
  }
}

}  // namespace hf::scene_builder
