#include "edit/layers.hpp"

#include <algorithm>
#include <cmath>

#include "state/surface.hpp"
#include "state/workspace.hpp"
#include "warp/warp.hpp"

namespace ibr {

Result<std::uint32_t> find_layer(const State& s, const std::string& which) {
  const std::string range = "0.." + std::to_string(s.layers.size() - 1);
  if (!which.empty() && which.find_first_not_of("0123456789") == std::string::npos) {
    const unsigned long long k = std::stoull(which.size() > 9 ? "999999999" : which);
    if (k >= s.layers.size()) return fail("layer " + which + " out of range (" + range + ")");
    return std::uint32_t(k);
  }
  for (std::size_t k = 0; k < s.layers.size(); ++k) {
    if (s.layers[k].name == which) return std::uint32_t(k);
  }
  return fail("no layer \"" + which + "\" (layers " + range + ")");
}

Status combine_layers(State& s, const std::vector<std::uint32_t>& layers) {
  if (layers.size() < 2) return fail("combine needs at least two layers");
  for (std::size_t a = 0; a < layers.size(); ++a) {
    for (std::size_t b = a + 1; b < layers.size(); ++b) {
      if (layers[a] == layers[b])
        return fail("layer " + std::to_string(layers[a]) + " is given twice");
    }
  }
  Layer& into = s.layers[layers[0]];
  for (std::size_t k = 1; k < layers.size(); ++k) {
    const Layer& from = s.layers[layers[k]];
    into.sublayers.insert(into.sublayers.end(), from.sublayers.begin(), from.sublayers.end());
  }
  // Delete the others, highest index first; the combined layer becomes active. The
  // clipboard's source follows its layer: into the combined one when it was merged.
  std::vector<std::uint32_t> gone(layers.begin() + 1, layers.end());
  std::sort(gone.rbegin(), gone.rend());
  std::uint32_t combined = layers[0];
  bool source_merged = false;
  if (s.clipboard) {
    for (std::uint32_t l : layers) source_merged = source_merged || s.clipboard->source_layer == l;
  }
  for (std::uint32_t g : gone) {
    s.layers.erase(s.layers.begin() + g);
    if (g < combined) --combined;
    if (s.clipboard && !source_merged && s.clipboard->source_layer > g) --s.clipboard->source_layer;
  }
  if (source_merged) s.clipboard->source_layer = combined;
  s.active_layer = combined;
  return {};
}

Status delete_layer(State& s, std::uint32_t layer) {
  if (s.layers.size() == 1) return fail("cannot delete the only layer");
  s.layers.erase(s.layers.begin() + layer);
  if (s.active_layer >= layer && s.active_layer > 0) --s.active_layer;
  // The clipboard keeps its pixels; its source index follows the layers below it, and is
  // layer 0 when its own source layer is the one deleted.
  if (s.clipboard) {
    std::uint32_t& src = s.clipboard->source_layer;
    src = src == layer ? 0 : src > layer ? src - 1 : src;
  }
  return {};
}

Status check_layer_name(const State& s, const std::string& name, std::int64_t except) {
  if (name.empty()) return fail("a layer name must not be empty");
  if (name.find_first_not_of("0123456789") == std::string::npos) {
    return fail("layer name \"" + name + "\" is all digits (it would read as an index)");
  }
  for (std::size_t k = 0; k < s.layers.size(); ++k) {
    if (std::int64_t(k) != except && s.layers[k].name == name) {
      return fail("a layer named \"" + name + "\" exists already");
    }
  }
  return {};
}

Status rename_layer(State& s, std::uint32_t layer, const std::string& name) {
  IBR_CHECK(check_layer_name(s, name, layer));
  for (std::size_t k = 0; k < s.layers.size(); ++k) {
    if (k != layer && s.layers[k].name == name)
      return fail("a layer named \"" + name + "\" exists already");
  }
  s.layers[layer].name = name;
  return {};
}

void transform_layer(State& s, std::uint32_t layer, const glm::dmat4& motion) {
  for (Sublayer& sub : s.layers[layer].sublayers)
    sub.world_from_object = motion * sub.world_from_object;
}

Result<glm::dvec3> layer_centroid(std::span<const Scene> scenes, const State& s,
                                  std::uint32_t layer) {
  glm::dvec3 sum(0.0);
  double n = 0;
  for (const Sublayer& sub : s.layers[layer].sublayers) {
    for (std::size_t c = 0; c < s.components.size(); ++c) {
      if (sub.masks[c] == "none") continue;
      const ComponentInfo* info = &component_info(scenes, s, c);
      if (info->skipped) continue;
      IBR_TRY(d, load_component(*info));
      IBR_TRY(mask, decode_mask(sub.masks[c], info->camera.width, info->camera.height));
      IBR_TRY(made, surface_of(sub, c, info->camera.width, info->camera.height));
      for (int j = 0; j < d.disparity.height; ++j) {
        for (int i = 0; i < d.disparity.width; ++i) {
          const std::size_t p = std::size_t(j) * d.disparity.width + i;
          const float disp = drawn_disparity(made, p, d.disparity.pixels[p]);
          if (!(disp > 0) || !mask[p]) continue;
          const glm::dvec3 w = world_point(info->camera, pixel_center(i), pixel_center(j), disp);
          sum += glm::dvec3(sub.world_from_object * glm::dvec4(w, 1.0));
          n += 1;
        }
      }
    }
  }
  if (n == 0) return fail("layer \"" + s.layers[layer].name + "\" has no pixel on");
  return sum / n;
}

}  // namespace ibr
