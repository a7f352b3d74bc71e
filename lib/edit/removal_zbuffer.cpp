// removal_zbuffer (edit/classify.hpp): no tunnelling through the hole an earlier removal left.
// After a cut, the view shows what lies behind the object where no remaining pixel covers its
// place; a second selection there (the rest of the object, with --more) would otherwise hit
// that background, the floor and the wall behind the object. The removed pixels still in the
// clipboard are drawn for the z-buffer only, so at their place the z-buffer holds the
// object's depth: what remains of the object there is hit, the background behind it is not.
#include <algorithm>

#include "edit/classify.hpp"
#include "state/mask.hpp"

namespace ibr {
namespace {

// The pixels of component c in clipboard sublayer `clip` that no layer of `state` has on
// (pasted pixels are drawn where their layer puts them, so they are no hole).
Mask removed_pixels(const State& state, const Sublayer& clip, std::size_t c) {
  const ComponentRef& cr = state.components[c];
  Mask removed = *decode_mask(clip.masks[c], cr.width, cr.height);  // valid: checked on read
  for (const Layer& layer : state.layers) {
    for (const Sublayer& sub : layer.sublayers) {
      if (sub.masks[c] == "none") continue;
      const Mask on = *decode_mask(sub.masks[c], cr.width, cr.height);
      for (std::size_t p = 0; p < removed.size(); ++p) removed[p] = removed[p] && !on[p];
    }
  }
  return removed;
}

}  // namespace

Result<Image> removal_zbuffer(RenderContext& ctx, const State& state, const DrawList& list,
                              const Camera& display, const Image& zb, std::uint64_t* drawn) {
  if (drawn) *drawn = 0;
  if (!state.clipboard || state.clipboard->source_layer != state.active_layer) return zb;
  std::vector<Mask> masks;  // reserved: items point into it
  std::size_t count = 0;
  for (const Sublayer& sub : state.clipboard->sublayers) {
    for (const std::string& m : sub.masks) count += m != "none";
  }
  masks.reserve(count);
  std::vector<DrawItem> items;
  std::uint64_t pixels = 0;
  for (const Sublayer& sub : state.clipboard->sublayers) {
    for (std::size_t c = 0; c < sub.masks.size(); ++c) {
      if (sub.masks[c] == "none") continue;
      const auto it = std::find_if(list.items.begin(), list.items.end(),
                                   [&](const DrawItem& d) { return d.component == c; });
      if (it == list.items.end()) continue;  // a reference the view does not draw
      Mask removed = removed_pixels(state, sub, c);
      const auto n = std::uint64_t(
          std::count_if(removed.begin(), removed.end(), [](std::uint8_t b) { return b != 0; }));
      if (n == 0) continue;
      pixels += n;
      masks.push_back(std::move(removed));
      DrawItem item = *it;
      item.mask = &masks.back();
      item.world_from_object = sub.world_from_object;
      item.color = nullptr;
      item.geometry_key = item.color_key = 0;  // another mask: render() keys it
      items.push_back(item);
    }
  }
  if (drawn) *drawn = pixels;
  if (items.empty()) return zb;
  IBR_TRY(r, render(ctx, items, display, classify_settings(state)));
  Image out = zb;
  for (std::size_t p = 0; p < out.pixels.size(); ++p) {
    const float z = r.z.pixels[p];
    if (z > 0 && z < kSkyZ && (!(out.pixels[p] > 0) || z < out.pixels[p])) out.pixels[p] = z;
  }
  return out;
}

}  // namespace ibr
