#include "state/surface.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

#include "state/state.hpp"

namespace ibr {

std::string encode_surface(const Surface& s) {
  std::string bytes;
  for (std::size_t k = 0; k < s.on.size(); ++k) {
    if (!s.on[k]) continue;
    const std::uint32_t u = std::bit_cast<std::uint32_t>(s.disparity[k]);
    for (int b = 0; b < 4; ++b) bytes += char((u >> (8 * b)) & 0xff);
  }
  return encode_mask(s.on) + ";" + to_base64(bytes);
}

std::string encode_packed_surface(const PackedSurface& s) {
  std::string bytes;
  bytes.reserve(4 * s.disparity.size());
  for (float v : s.disparity) {
    const std::uint32_t u = std::bit_cast<std::uint32_t>(v);
    for (int b = 0; b < 4; ++b) bytes += char((u >> (8 * b)) & 0xff);
  }
  return encode_mask(s.on) + ";" + to_base64(bytes);
}

Result<PackedSurface> decode_packed_surface(const std::string& text, int width, int height) {
  const std::size_t semi = text.find(';');
  if (semi == std::string::npos) return fail("disparity: expected \"<mask>;<base64 disparities>\"");
  IBR_TRY(on, decode_mask(text.substr(0, semi), width, height));
  IBR_TRY(bytes, from_base64(text.substr(semi + 1), "disparity"));
  std::size_t n = 0;
  for (std::uint8_t v : on) n += v != 0;
  if (bytes.size() != 4 * n) {
    return fail("disparity: " + std::to_string(bytes.size() / 4.0) + " values for " +
                std::to_string(n) + " pixels");
  }
  PackedSurface s{std::move(on), std::vector<float>(n)};
  for (std::size_t k = 0, at = 0; k < n; ++k) {
    std::uint32_t u = 0;
    for (int b = 0; b < 4; ++b) u |= std::uint32_t((unsigned char)bytes[at++]) << (8 * b);
    const float v = std::bit_cast<float>(u);
    if (!(std::isfinite(v) && v > 0)) return fail("disparity: a value is not a positive number");
    s.disparity[k] = v;
  }
  return s;
}

Result<Surface> decode_surface(const std::string& text, int width, int height) {
  IBR_TRY(packed, decode_packed_surface(text, width, height));
  Surface s{std::move(packed.on), std::vector<float>(std::size_t(width) * height, 0.f)};
  for (std::size_t k = 0, at = 0; k < s.on.size(); ++k) {
    if (s.on[k]) s.disparity[k] = packed.disparity[at++];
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
    if (b.on[k]) a.on[k] = 1, a.disparity[k] = b.disparity[k];
  }
  return encode_surface(a);
}

}  // namespace ibr
