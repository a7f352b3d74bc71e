// Surfaces that an edit made (docs/design.md §6.11, docs/state.md "surface"): per sublayer and
// component, for some of its reference pixels, a generalized disparity (warp/warp.hpp,
// core/conventions.hpp: 1 / z for a canonical P, kSkyDisparity for the sky) and a linear RGB
// color, which they draw with instead of the reference's own: what those pixels show in place
// of what the reference photographed. ibr-fill makes them for the pixels a removal revealed.
// Paint (state/paint.hpp) lies over a surface's color as over a reference's: erasing it brings
// the surface's color back. Like paint they travel with their pixels through cut, paste and
// import, and a state grows with them, not with the pixel count.
//
// Text form: the mask of the pixels (state/mask.hpp), ";", base64 of little-endian IEEE
// float32 disparities, one per pixel of the mask in row-major order, ";", base64 of float32
// r, g, b per pixel in the same order (paint's encoding). The encoding is unique; decoding
// refuses counts that differ from the mask's, a disparity that is not a positive finite number
// and a color that is not finite.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "state/mask.hpp"

namespace ibr {

struct Surface {
  Mask on;                       // width * height, nonzero = the pixel has this surface
  std::vector<float> disparity;  // width * height, meaningful where on
  std::vector<glm::vec3> color;  // width * height, linear RGB, meaningful where on
};

// The packed form: `disparity[k]` and `colors[k]` are the k-th on pixel's, in row-major order.
struct PackedSurface {
  Mask on;
  std::vector<float> disparity;
  std::vector<glm::vec3> colors;
};

std::string encode_surface(const Surface& surface);
// The same text from the packed form.
std::string encode_packed_surface(const PackedSurface& surface);
Result<PackedSurface> decode_packed_surface(const std::string& text, int width, int height);
Result<Surface> decode_surface(const std::string& text, int width, int height);

// The disparity pixel p draws with: the surface's where it has one (`s` may be empty), else
// `own` (the reference's).
inline float drawn_disparity(const Surface& s, std::size_t p, float own) {
  return !s.on.empty() && s.on[p] ? s.disparity[p] : own;
}

struct Sublayer;  // state/state.hpp
// The surface sublayer `sub` gives component c (w x h), decoded; empty (no pixels) when none.
Result<Surface> surface_of(const Sublayer& sub, std::size_t c, int width, int height);

// The pixels of component c that `sub` draws with a surface of its own: on in its mask and in
// its surface (w x h); all off when it has none. The sublayer must be valid (a state's).
Mask surfaced_pixels(const Sublayer& sub, std::size_t c, int width, int height);

// The surface of `text` on the pixels where `keep` is `on` (nonzero == on); empty when none
// remains. `text` must be valid (a state's, checked on read).
std::string surface_where(const std::string& text, const Mask& keep, bool on, int width,
                          int height);
// `add` over `into` (either may be empty): where both have a pixel, `add`'s.
std::string merged_surface(const std::string& into, const std::string& add, int width, int height);

}  // namespace ibr
