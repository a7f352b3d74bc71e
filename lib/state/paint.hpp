// Paint colors (thesis §6.2.2-6.2.4: the color array beside each mask's bit array; docs/design.md
// §5.2, §6.8): per sublayer and component, a linear RGB color for the painted reference pixels
// only, so a state grows with the paint, not with the pixel count. A painted pixel draws with its
// paint color instead of the reference color (or the color of a surface an edit made,
// state/surface.hpp); erasing paint brings that color back.
//
// Text form: the mask of the painted pixels (state/mask.hpp), then ";", then base64 of
// little-endian IEEE float32 r, g, b for each painted pixel in row-major order. float32 keeps
// relative precision 6e-8: re-lighting that adds then subtracts a light restores the colors to
// well within 1e-5. The encoding of a paint is unique.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "state/mask.hpp"

namespace ibr {

struct Paint {
  Mask painted;                  // width * height, nonzero = painted
  std::vector<glm::vec3> color;  // width * height, meaningful where painted
};

Paint no_paint(int width, int height);
std::string encode_paint(const Paint& paint);

// The painted pixels' colors alone: `colors[k]` is the k-th painted pixel's, in row-major order
// (the text form's order), so it takes 12 bytes per painted pixel instead of 12 per pixel.
struct PackedPaint {
  Mask painted;                   // width * height, nonzero = painted
  std::vector<glm::vec3> colors;  // one per painted pixel
};

// The text of a packed paint (the same text encode_paint gives for the same pixels and colors).
std::string encode_packed_paint(const PackedPaint& paint);

// Refuses bad masks or base64, a color count that differs from the painted count, and
// non-finite colors.
Result<PackedPaint> decode_packed_paint(const std::string& text, int width, int height);
// decode_packed_paint, each color at its pixel.
Result<Paint> decode_paint(const std::string& text, int width, int height);

}  // namespace ibr
