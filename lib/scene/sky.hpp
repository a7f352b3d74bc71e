// The sky at import (core/conventions.hpp, SKY): depth that no ray hit is written by renderers
// and sensors as a value of their own (Blender 1e10, half-float 65504, +Inf, a declared far
// value) and would otherwise be taken for a surface that far away. A component declares it
// with its manifest's depth_max; these functions find it in the stored depth and declare it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/image.hpp"
#include "core/json_io.hpp"
#include "core/result.hpp"

namespace ibr {

// What one depth image's stored values (channel 0) say of the sky.
struct SkyValue {
  double value = 0;          // the no-hit value (finite), or 0 where only +Inf is sky
  double rest_max = 0;       // the largest stored value of the other valid pixels (0: none)
  std::uint64_t pixels = 0;  // sky pixels: the value's and +Inf
  std::uint64_t total = 0;   // pixels of the image
};
// The no-hit value of `depth`, when it has one: +Inf on any pixel, or one finite value
// repeated exactly on at least 16 pixels and 0.1% of them, at least 10 times the largest of
// the other positive values (a sensor's range clamp, near the rest, is not sky).
std::optional<SkyValue> find_sky_value(const Image& depth);

// The depth_max to declare for what find_sky_value found: its value, or FLT_MAX where only
// +Inf is sky (stored values >= depth_max are sky: +Inf alone then).
double sky_depth_max(const SkyValue& sky);

// What declare_sky did, for its warning.
struct SkyDeclared {
  int components = 0;                   // components given a depth_max
  std::uint64_t pixels = 0, total = 0;  // their sky pixels, and all their pixels
  double value = 0, rest_max = 0;       // the largest no-hit value, the largest other value
  bool infinite = false;                // some sky was +Inf
};
// Sets "depth_max" on the components of `manifest` (a manifest document whose paths resolve
// against `manifest_path`'s folder, as the importers return it): `depth_max` on every one when
// given (> 0), else on each whose stored depth find_sky_value finds sky in (reading every
// depth file; components that declare one already keep it). Errors: a depth file that does
// not read.
Result<SkyDeclared> declare_sky(Json& manifest, const std::filesystem::path& manifest_path,
                                std::optional<double> depth_max);

// The warning of a detection: "sky (no ray hit) taken from the depth: 1e+10 on 29826 pixels
// of 4 components (9.30%), far beyond the rest (at most 12.4); declared as depth_max (set it
// with --depth-max)".
std::string sky_warning(const SkyDeclared& d);

}  // namespace ibr
