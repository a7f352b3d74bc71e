// Finding and declaring the sky at import (scene/sky.hpp).
#include "scene/sky.hpp"

#include <cfloat>
#include <cmath>
#include <cstdio>

#include "scene/scene.hpp"

namespace ibr {

namespace fs = std::filesystem;

std::optional<SkyValue> find_sky_value(const Image& depth) {
  SkyValue s;
  s.total = std::uint64_t(depth.width) * std::uint64_t(depth.height);
  const std::size_t step = std::size_t(depth.channels);
  std::uint64_t infinite = 0, at_max = 0;
  double top = 0, below = 0;  // the largest finite positive value, the largest under it
  for (std::size_t k = 0; k < depth.pixels.size(); k += step) {
    const double v = depth.pixels[k];
    if (v == HUGE_VAL) {
      ++infinite;
    } else if (std::isfinite(v) && v > 0) {
      if (v > top) {
        below = top, top = v, at_max = 1;
      } else if (v == top) {
        ++at_max;
      } else if (v > below) {
        below = v;
      }
    }
  }
  const bool repeated = at_max >= 16 && double(at_max) >= 1e-3 * double(s.total);
  if (repeated && top >= 10 * below) {
    s.value = top, s.rest_max = below, s.pixels = at_max + infinite;
    return s;
  }
  if (infinite == 0) return std::nullopt;
  s.rest_max = top, s.pixels = infinite;
  return s;
}

double sky_depth_max(const SkyValue& sky) {
  return sky.value > 0 ? sky.value : double(FLT_MAX);
}

Result<SkyDeclared> declare_sky(Json& manifest, const fs::path& manifest_path,
                                std::optional<double> depth_max) {
  SkyDeclared out;
  if (!manifest.contains("components") || !manifest["components"].is_array()) return out;
  const fs::path base = manifest_path.parent_path();
  for (Json& c : manifest["components"]) {
    if (depth_max) {
      c["depth_max"] = *depth_max;
      ++out.components;
      continue;
    }
    if (c.contains("depth_max") || !c.contains("depth") || !c["depth"].is_string()) continue;
    const std::string channel = c.value("depth_channel", std::string());
    IBR_TRY(depth, read_depth_file(base / c["depth"].get<std::string>(), channel));
    const std::optional<SkyValue> sky = find_sky_value(depth);
    if (!sky) continue;
    c["depth_max"] = sky_depth_max(*sky);
    ++out.components;
    out.pixels += sky->pixels, out.total += sky->total;
    out.value = std::max(out.value, sky->value);
    out.rest_max = std::max(out.rest_max, sky->rest_max);
    out.infinite = out.infinite || sky->value == 0;
  }
  return out;
}

std::string sky_warning(const SkyDeclared& d) {
  char buf[384];
  char value[48] = "+Inf";
  if (d.value > 0) std::snprintf(value, sizeof value, "%g%s", d.value, d.infinite ? " and +Inf" : "");
  std::snprintf(buf, sizeof buf,
                "sky (no ray hit) taken from the depth: %s on %llu pixels of %d component%s "
                "(%.2f%%), far beyond the rest (at most %g); declared as depth_max (set it with "
                "--depth-max)",
                value, static_cast<unsigned long long>(d.pixels), d.components,
                d.components == 1 ? "" : "s", 100.0 * double(d.pixels) / double(d.total),
                d.rest_max);
  return buf;
}

}  // namespace ibr
