// The state validator (state/check.hpp): every invariant of docs/state.md on the in-memory
// state, each error named by the JSON path of the field that breaks it.
#include "state/check.hpp"

#include <cmath>
#include <set>
#include <string>

#include "state/surface.hpp"

namespace ibr {

Status check_world_from_object(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return fail("the transform is not finite");
    }
  }
  if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1)
    return fail("the transform is not affine (its last row must be 0 0 0 1)");
  const glm::dmat3 a(m);
  const double axes = glm::length(a[0]) * glm::length(a[1]) * glm::length(a[2]);
  if (!(std::abs(glm::determinant(a)) > 1e-12 * axes)) return fail("the transform is singular");
  return {};
}

namespace {

std::string at(const std::string& path, std::size_t k) {
  return path + "[" + std::to_string(k) + "]";
}

Status check_sublayers(const State& s, const std::vector<Sublayer>& subs, const std::string& path) {
  if (subs.size() > kMaxLayers)
    return fail(path + ": more than " + std::to_string(kMaxLayers) + " sublayers");
  for (std::size_t q = 0; q < subs.size(); ++q) {
    const Sublayer& sub = subs[q];
    const std::string where = at(path, q);
    if (auto ok = check_world_from_object(sub.world_from_object); !ok)
      return fail_with(where + ".world_from_object", ok.error());
    if (sub.masks.size() != s.components.size()) {
      return fail(where + ".masks: expected one mask per component (" +
                  std::to_string(s.components.size()) + ")");
    }
    for (std::size_t c = 0; c < sub.masks.size(); ++c) {
      const ComponentRef& comp = s.components[c];
      if (auto m = decode_mask(sub.masks[c], comp.width, comp.height); !m)
        return fail_with(where + ".masks." + comp.name, m.error());
    }
    for (const auto& [c, text] : sub.paint) {
      if (c >= s.components.size())
        return fail(where + ".paint: no component " + std::to_string(c));
      const ComponentRef& comp = s.components[c];
      if (auto p = decode_packed_paint(text, comp.width, comp.height); !p)
        return fail_with(where + ".paint." + comp.name, p.error());
    }
    for (const auto& [c, text] : sub.surface) {
      if (c >= s.components.size())
        return fail(where + ".surface: no component " + std::to_string(c));
      const ComponentRef& comp = s.components[c];
      if (auto p = decode_packed_surface(text, comp.width, comp.height); !p)
        return fail_with(where + ".surface." + comp.name, p.error());
    }
  }
  return {};
}

bool finite(const double* v, int n) {
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(v[k])) return false;
  }
  return true;
}

}  // namespace

Status check_state(const State& s) {
  if (s.scenes.empty()) return fail("scenes: no scene");
  for (std::size_t k = 0; k < s.scenes.size(); ++k) {
    const SceneFingerprint& fp = s.scenes[k].fingerprint;
    if (fp.fields.empty() && fp.components.empty() && fp.legacy.empty())
      return fail(at("scenes", k) + ".fingerprint: must not be empty");
  }
  if (s.components.size() > kMaxComponents)
    return fail("components: more than " + std::to_string(kMaxComponents) + " components");
  std::set<std::string> names;
  for (std::size_t k = 0; k < s.components.size(); ++k) {
    const ComponentRef& c = s.components[k];
    const std::string where = at("components", k);
    if (c.scene >= s.scenes.size()) return fail(where + ".scene: no such scene index");
    if (c.name.empty()) return fail(where + ".name: must not be empty");
    if (c.component.empty()) return fail(where + ".component: must not be empty");
    if (c.width <= 0 || c.height <= 0 || c.width > kMaxImagePixels / c.height)
      return fail(where + ": bad component size");
    if (!names.insert(c.name).second) return fail(where + ".name: duplicate component name");
    for (std::size_t e = 0; e < k; ++e) {
      if (s.components[e].scene == c.scene && s.components[e].component == c.component)
        return fail(where + ": component \"" + c.component + "\" of scene " +
                    std::to_string(c.scene) + " listed twice");
    }
  }
  if (s.layers.size() > kMaxLayers)
    return fail("layers: more than " + std::to_string(kMaxLayers) + " layers");
  if (s.layers.empty()) return fail("layers: a state needs at least one layer");
  for (std::size_t k = 0; k < s.layers.size(); ++k) {
    const std::string where = at("layers", k);
    if (s.layers[k].name.empty()) return fail(where + ".name: must not be empty");
    IBR_CHECK(check_sublayers(s, s.layers[k].sublayers, where + ".sublayers"));
  }
  if (s.active_layer >= s.layers.size()) {
    return fail("active_layer: layer " + std::to_string(s.active_layer) + " out of range (0.." +
                std::to_string(s.layers.size() - 1) + ")");
  }
  if (s.views.size() > kMaxLayers)
    return fail("views: more than " + std::to_string(kMaxLayers) + " views");
  if (s.views.empty()) return fail("views: a state needs at least one display view");
  std::set<std::string> view_names;
  for (std::size_t k = 0; k < s.views.size(); ++k) {
    const DisplayView& v = s.views[k];
    const std::string where = at("views", k);
    if (v.name.empty()) return fail(where + ".name: must not be empty");
    const Camera& c = v.camera;
    if (c.width <= 0 || c.height <= 0 || c.width > 65536 || c.height > 65536)
      return fail(where + ".camera: width and height must be in 1..65536");
    if (!finite(&c.eyep[0], 3) || !finite(&c.P[0][0], 9))
      return fail(where + ".camera: the camera is not finite");
    if (!view_names.insert(v.name).second) return fail(where + ".name: duplicate view name");
  }
  if (!view_names.count(s.active_view))
    return fail("active_view: no view \"" + s.active_view + "\"");
  if (s.clipboard) {
    if (s.clipboard->source_layer >= s.layers.size())
      return fail("clipboard.source_layer: layer out of range");
    IBR_CHECK(check_sublayers(s, s.clipboard->sublayers, "clipboard.sublayers"));
  }
  if (!(s.render.skin_threshold > 0 && s.render.skin_threshold <= 1))
    return fail("render.skin_threshold: must be in (0, 1]");
  for (std::size_t k = 0; k < s.render.disabled.size(); ++k) {
    if (!names.count(s.render.disabled[k]))
      return fail(at("render.disabled", k) + ": no component \"" + s.render.disabled[k] + "\"");
  }
  return {};
}

}  // namespace ibr
