#include "state/paint.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

namespace ibr {

Paint no_paint(int width, int height) {
  const std::size_t n = std::size_t(width) * height;
  return Paint{Mask(n, 0), std::vector<glm::vec3>(n, glm::vec3(0.f))};
}

std::string encode_paint(const Paint& p) {
  std::string bytes;
  for (std::size_t k = 0; k < p.painted.size(); ++k) {
    if (!p.painted[k]) continue;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t u = std::bit_cast<std::uint32_t>(p.color[k][c]);
      for (int b = 0; b < 4; ++b) bytes += char((u >> (8 * b)) & 0xff);
    }
  }
  return encode_mask(p.painted) + ";" + to_base64(bytes);
}

std::string encode_packed_paint(const PackedPaint& p) {
  std::string bytes;
  bytes.reserve(12 * p.colors.size());
  for (const glm::vec3& c : p.colors) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = std::bit_cast<std::uint32_t>(c[k]);
      for (int b = 0; b < 4; ++b) bytes += char((u >> (8 * b)) & 0xff);
    }
  }
  return encode_mask(p.painted) + ";" + to_base64(bytes);
}

Result<PackedPaint> decode_packed_paint(const std::string& text, int width, int height) {
  const std::size_t semi = text.find(';');
  if (semi == std::string::npos) return fail("paint: expected \"<mask>;<base64 colors>\"");
  IBR_TRY(painted, decode_mask(text.substr(0, semi), width, height));
  IBR_TRY(bytes, from_base64(text.substr(semi + 1), "paint"));
  std::size_t n = 0;
  for (std::uint8_t v : painted) n += v != 0;
  if (bytes.size() != 12 * n) {
    return fail("paint: " + std::to_string(bytes.size() / 12.0) + " colors for " +
                std::to_string(n) + " painted pixels");
  }
  PackedPaint p{std::move(painted), std::vector<glm::vec3>(n)};
  for (std::size_t k = 0, at = 0; k < n; ++k) {
    for (int c = 0; c < 3; ++c) {
      std::uint32_t u = 0;
      for (int b = 0; b < 4; ++b) u |= std::uint32_t((unsigned char)bytes[at++]) << (8 * b);
      const float v = std::bit_cast<float>(u);
      if (!std::isfinite(v)) return fail("paint: a color is not finite");
      p.colors[k][c] = v;
    }
  }
  return p;
}

Result<Paint> decode_paint(const std::string& text, int width, int height) {
  IBR_TRY(packed, decode_packed_paint(text, width, height));
  Paint p{std::move(packed.painted),
          std::vector<glm::vec3>(std::size_t(width) * height, glm::vec3(0.f))};
  for (std::size_t k = 0, at = 0; k < p.painted.size(); ++k) {
    if (p.painted[k]) p.color[k] = packed.colors[at++];
  }
  return p;
}

}  // namespace ibr
