// Thesis §6.2.2 (commit: warp the reference pixels into the painted region, copy the display
// color into the mask's color array), §6.2.4 (Erase Paint: reset those entries) and §6.3.2
// (painting light: c ± w (n·d)^e l, or × c with a black light, committed like paint). Light is
// applied to each reference pixel's own color rather than to the display's interpolated color,
// so adding and then subtracting a colored light restores every pixel (a black light scales c:
// add then subtract leaves c (1 - (w f)^2)). Strokes compound, as in the thesis.
#include "edit/paint.hpp"

#include <cmath>
#include <utility>

#include "scene/pack.hpp"
#include "state/surface.hpp"
#include "state/workspace.hpp"

namespace ibr {
namespace {

// Calls f(paint, sublayer, c, hit mask, landing) for every component hit in the active layer and
// stores the paint back (dropping it when nothing stays painted).
template <typename F>
void for_each_hit_paint(State& state, const Hits& hits, F&& f) {
  Layer& layer = state.layers[state.active_layer];
  for (std::size_t q = 0; q < hits.masks.size(); ++q) {
    Sublayer& sub = layer.sublayers[q];
    for (std::size_t c = 0; c < hits.masks[q].size(); ++c) {
      const Mask& hit = hits.masks[q][c];
      if (hit.empty()) continue;
      const ComponentRef& cr = state.components[c];
      auto it = sub.paint.find(std::uint32_t(c));
      Paint p = it == sub.paint.end() ? no_paint(cr.width, cr.height)
                                      : *decode_paint(it->second, cr.width, cr.height);
      static const std::vector<std::uint32_t> kNone;
      const std::vector<std::uint32_t>& at = hits.landing.empty() ? kNone : hits.landing[q][c];
      f(p, std::as_const(sub), c, hit, at);
      bool any = false;
      for (std::uint8_t v : p.painted) any = any || v;
      if (any) {
        sub.paint[std::uint32_t(c)] = encode_paint(p);
      } else if (it != sub.paint.end()) {
        sub.paint.erase(it);
      }
    }
  }
}

}  // namespace

void commit_paint(State& state, const Hits& hits, const std::vector<glm::vec3>& display) {
  for_each_hit_paint(state, hits,
                     [&](Paint& p, const Sublayer&, std::size_t, const Mask& hit,
                         const std::vector<std::uint32_t>& at) {
                       for (std::size_t k = 0; k < hit.size(); ++k) {
                         if (hit[k]) p.painted[k] = 1, p.color[k] = display[at[k]];
                       }
                     });
}

void commit_flat_paint(State& state, const Hits& hits, const glm::vec3& color) {
  for_each_hit_paint(state, hits,
                     [&](Paint& p, const Sublayer&, std::size_t, const Mask& hit,
                         const std::vector<std::uint32_t>&) {
                       for (std::size_t k = 0; k < hit.size(); ++k) {
                         if (hit[k]) p.painted[k] = 1, p.color[k] = color;
                       }
                     });
}

void erase_paint(State& state, const Hits& hits) {
  for_each_hit_paint(state, hits,
                     [&](Paint& p, const Sublayer&, std::size_t, const Mask& hit,
                         const std::vector<std::uint32_t>&) {
                       for (std::size_t k = 0; k < hit.size(); ++k) {
                         if (hit[k]) p.painted[k] = 0, p.color[k] = glm::vec3(0.f);
                       }
                     });
}

Status apply_light(State& state, const Hits& hits, const DrawList& list,
                   const std::vector<glm::vec3>& normals, const Light& light) {
  // Each hit component's reference color: the draw list's, else read here (a component the
  // view's reference selection left out is still hit: classify tests every drawn component).
  // Read before anything changes, so an unreadable file leaves the state as it was.
  std::vector<const Image*> reference(state.components.size(), nullptr);
  for (const DrawItem& it : list.items) reference[it.component] = &it.data->color;
  std::vector<Image> read(state.components.size());
  for (const auto& per_sublayer : hits.masks) {
    for (std::size_t c = 0; c < per_sublayer.size(); ++c) {
      if (per_sublayer[c].empty() || reference[c]) continue;
      auto color = load_component_color(component_info(list.scenes, state, c));
      if (!color) return fail_with(state.components[c].name, color.error());
      read[c] = std::move(*color);
      reference[c] = &read[c];
    }
  }
  const bool diffuse = light.color == glm::vec3(0.f);
  const double sign = light.subtract ? -1.0 : 1.0;
  for_each_hit_paint(
      state, hits,
      [&](Paint& p, const Sublayer& sub, std::size_t c, const Mask& hit,
          const std::vector<std::uint32_t>& at) {
        const Image& ref = *reference[c];
        // Where the sublayer draws a surface of its own (ibr-fill's), its color is the base.
        const ComponentRef& cr = state.components[c];
        const Surface made = *surface_of(sub, c, cr.width, cr.height);  // checked on read
        for (std::size_t k = 0; k < hit.size(); ++k) {
          if (!hit[k]) continue;
          const glm::dvec3 n(normals[at[k]]);
          const double nd = glm::dot(n, light.direction);
          const double f = nd > 0 ? std::pow(nd, light.exponent) : 0.0;
          const float* rgb = &ref.pixels[k * ref.channels];
          glm::vec3 col = p.painted[k]                     ? p.color[k]
                          : !made.on.empty() && made.on[k] ? made.color[k]
                                                           : glm::vec3(rgb[0], rgb[1], rgb[2]);
          const glm::vec3 l = diffuse ? col : light.color;
          for (int ch = 0; ch < 3; ++ch)
            col[ch] = float(double(col[ch]) + sign * light.brightness * f * double(l[ch]));
          p.painted[k] = 1;
          p.color[k] = col;
        }
      });
  return {};
}

}  // namespace ibr
