#include "state/surface.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

#include "state/state.hpp"

namespace ibr {
namespace {

void put(std::string& bytes, float v) {
  const std::uint32_t u = std::bit_cast<std::uint32_t>(v);
  for (int b = 0; b < 4; ++b) bytes += char((u >> (8 * b)) & 0xff);
}

float get(const std::string& bytes, std::size_t& at) {
  std::uint32_t u = 0;
  for (int b = 0; b < 4; ++b) u |= std::uint32_t((unsigned char)bytes[at++]) << (8 * b);
  return std::bit_cast<float>(u);
}

std::string text_of(const Mask& on, const std::string& disparities, const std::string& colors) {
  return encode_mask(on) + ";" + to_base64(disparities) + ";" + to_base64(colors);
}

PackedSurface packed(const Surface& s) {
  PackedSurface p{s.on, {}, {}};
  for (std::size_t k = 0; k < s.on.size(); ++k) {
    if (!s.on[k]) continue;
    p.disparity.push_back(s.disparity[k]);
    p.colors.push_back(s.color[k]);
  }
  return p;
}

}  // namespace

std::string encode_surface(const Surface& s) {
  return encode_packed_surface(packed(s));
}

std::string encode_packed_surface(const PackedSurface& s) {
  std::string disparities, colors;
  disparities.reserve(4 * s.disparity.size());
  colors.reserve(12 * s.colors.size());
  for (float v : s.disparity) put(disparities, v);
  for (const glm::vec3& c : s.colors) put(colors, c.r), put(colors, c.g), put(colors, c.b);
  return text_of(s.on, disparities, colors);
}

Result<PackedSurface> decode_packed_surface(const std::string& text, int width, int height) {
  const std::size_t semi = text.find(';');
  const std::size_t semi2 = semi == std::string::npos ? semi : text.find(';', semi + 1);
  if (semi2 == std::string::npos)
    return fail("surface: expected \"<mask>;<base64 disparities>;<base64 colors>\"");
  IBR_TRY(on, decode_mask(text.substr(0, semi), width, height));
  IBR_TRY(disparities, from_base64(text.substr(semi + 1, semi2 - semi - 1), "surface"));
  IBR_TRY(colors, from_base64(text.substr(semi2 + 1), "surface"));
  std::size_t n = 0;
  for (std::uint8_t v : on) n += v != 0;
  if (disparities.size() != 4 * n || colors.size() != 12 * n) {
    return fail("surface: " + std::to_string(disparities.size() / 4.0) + " disparities and " +
                std::to_string(colors.size() / 12.0) + " colors for " + std::to_string(n) +
                " pixels");
  }
  PackedSurface s{std::move(on), std::vector<float>(n), std::vector<glm::vec3>(n)};
  for (std::size_t k = 0, at = 0, ac = 0; k < n; ++k) {
    const float v = get(disparities, at);
    if (!(std::isfinite(v) && v > 0)) return fail("surface: a disparity is not a positive number");
    s.disparity[k] = v;
    for (int ch = 0; ch < 3; ++ch) {
      s.colors[k][ch] = get(colors, ac);
      if (!std::isfinite(s.colors[k][ch])) return fail("surface: a color is not finite");
    }
  }
  return s;
}

Result<Surface> decode_surface(const std::string& text, int width, int height) {
  IBR_TRY(p, decode_packed_surface(text, width, height));
  const std::size_t n = std::size_t(width) * height;
  Surface s{std::move(p.on), std::vector<float>(n, 0.f), std::vector<glm::vec3>(n, glm::vec3(0.f))};
  for (std::size_t k = 0, at = 0; k < n; ++k) {
    if (!s.on[k]) continue;
    s.disparity[k] = p.disparity[at];
    s.color[k] = p.colors[at++];
  }
  return s;
}

Result<Surface> surface_of(const Sublayer& sub, std::size_t c, int width, int height) {
  const auto it = sub.surface.find(std::uint32_t(c));
  if (it == sub.surface.end()) return Surface{};
  return decode_surface(it->second, width, height);
}

Mask surfaced_pixels(const Sublayer& sub, std::size_t c, int width, int height) {
  Mask out(std::size_t(width) * height, 0);
  const auto it = sub.surface.find(std::uint32_t(c));
  if (it == sub.surface.end()) return out;
  const Mask on = *decode_mask(sub.masks[c], width, height);  // valid: checked on read
  const Mask made = decode_packed_surface(it->second, width, height)->on;
  for (std::size_t p = 0; p < out.size(); ++p) out[p] = on[p] && made[p];
  return out;
}

std::string surface_where(const std::string& text, const Mask& keep, bool on, int width,
                          int height) {
  Surface s = *decode_surface(text, width, height);
  bool any = false;
  for (std::size_t k = 0; k < s.on.size(); ++k) {
    s.on[k] = s.on[k] && (keep[k] != 0) == on;
    any = any || s.on[k];
  }
  return any ? encode_surface(s) : std::string();
}

std::string merged_surface(const std::string& into, const std::string& add, int width, int height) {
  if (into.empty()) return add;
  if (add.empty()) return into;
  Surface a = *decode_surface(into, width, height);
  const Surface b = *decode_surface(add, width, height);
  for (std::size_t k = 0; k < a.on.size(); ++k) {
    if (b.on[k]) a.on[k] = 1, a.disparity[k] = b.disparity[k], a.color[k] = b.color[k];
  }
  return encode_surface(a);
}

}  // namespace ibr
