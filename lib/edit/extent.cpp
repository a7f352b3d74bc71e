// Bounding boxes and centroids of the on pixels (edit/extent.hpp): every valid reference pixel
// that a sublayer has on, warped to its 3D point (warp/warp.hpp world_point) and moved by the
// sublayer's world_from_object, accumulated per component and per layer.
#include "edit/extent.hpp"

#include <algorithm>
#include <sstream>

#include "core/conventions.hpp"
#include "state/mask.hpp"
#include "state/surface.hpp"
#include "state/workspace.hpp"
#include "warp/warp.hpp"

namespace ibr {

namespace {

struct Accumulator {
  std::uint64_t n = 0;
  glm::dvec3 lo{0.0}, hi{0.0}, sum{0.0};
  void add(const glm::dvec3& p) {
    lo = n ? glm::min(lo, p) : p;
    hi = n ? glm::max(hi, p) : p;
    sum += p;
    ++n;
  }
  Extent extent() const {
    Extent e;
    e.points = n;
    if (n) e.min = lo, e.max = hi, e.centroid = sum / double(n);
    return e;
  }
};

Json vec(const glm::dvec3& v) {
  return Json::array({v.x, v.y, v.z});
}

Json extent_json(const std::string& name, const Extent& e) {
  Json j{{"name", name}, {"points", e.points}};
  j["min"] = e.points ? vec(e.min) : Json();
  j["max"] = e.points ? vec(e.max) : Json();
  j["centroid"] = e.points ? vec(e.centroid) : Json();
  return j;
}

std::string text(const glm::dvec3& v) {
  std::ostringstream o;
  o << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return o.str();
}

std::string extent_text(const Extent& e) {
  if (!e.points) return "no point\n";
  return std::to_string(e.points) + " points, min " + text(e.min) + ", max " + text(e.max) +
         ", centroid " + text(e.centroid) + "\n";
}

}  // namespace

Result<SceneExtents> scene_extents(std::span<const Scene> scenes, const State& state) {
  std::vector<Accumulator> comps(state.components.size()), layers(state.layers.size());
  SceneExtents out;
  for (std::size_t c = 0; c < state.components.size(); ++c) {
    const ComponentInfo& info = component_info(scenes, state, c);
    out.component_names.push_back(info.name);
    bool used = false;
    for (const Layer& l : state.layers) {
      for (const Sublayer& sub : l.sublayers) used = used || sub.masks[c] != "none";
    }
    if (!used || info.skipped) continue;
    IBR_TRY(d, load_component(info));
    const int w = d.disparity.width, h = d.disparity.height;
    for (std::size_t k = 0; k < state.layers.size(); ++k) {
      for (const Sublayer& sub : state.layers[k].sublayers) {
        if (sub.masks[c] == "none") continue;
        IBR_TRY(mask, decode_mask(sub.masks[c], w, h));
        IBR_TRY(made, surface_of(sub, c, w, h));  // what ibr-fill made draws at its own depth
        for (int j = 0; j < h; ++j) {
          for (int i = 0; i < w; ++i) {
            const std::size_t p = std::size_t(j) * w + i;
            const float disp = drawn_disparity(made, p, d.disparity.pixels[p]);
            if (!(disp > 0) || is_sky(disp) || !mask[p]) continue;
            const glm::dvec3 o = world_point(info.camera, pixel_center(i), pixel_center(j), disp);
            const glm::dvec3 q(sub.world_from_object * glm::dvec4(o, 1.0));
            comps[c].add(q);
            layers[k].add(q);
          }
        }
      }
    }
  }
  for (const Accumulator& a : comps) out.components.push_back(a.extent());
  for (const Accumulator& a : layers) out.layers.push_back(a.extent());
  return out;
}

Json extents_json(const SceneExtents& e, const State& state) {
  Json comps = Json::array(), layers = Json::array();
  for (std::size_t c = 0; c < e.components.size(); ++c)
    comps.push_back(extent_json(e.component_names[c], e.components[c]));
  for (std::size_t k = 0; k < e.layers.size(); ++k)
    layers.push_back(extent_json(state.layers[k].name, e.layers[k]));
  return Json{{"components", comps}, {"layers", layers}};
}

std::string format_extents(const SceneExtents& e, const State& state) {
  Extent all;
  glm::dvec3 sum(0.0);
  for (const Extent& l : e.layers) {
    if (!l.points) continue;
    all.min = all.points ? glm::min(all.min, l.min) : l.min;
    all.max = all.points ? glm::max(all.max, l.max) : l.max;
    all.points += l.points;
    sum += l.centroid * double(l.points);
  }
  if (all.points) all.centroid = sum / double(all.points);
  std::string out = "extent: " + extent_text(all);
  for (std::size_t k = 0; k < e.layers.size() && e.layers.size() > 1; ++k)
    out += "  layer " + state.layers[k].name + ": " + extent_text(e.layers[k]);
  return out;
}

}  // namespace ibr
