// Describing scenes: the per-component check of `ibr-scene --check`, the summary of
// `ibr-info` (text and JSON) and the contact sheet of reference images (thesis Fig. 5.6).
#pragma once

#include <filesystem>
#include <span>

#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/json_io.hpp"
#include "scene/scene.hpp"

namespace ibr {

struct ComponentCheck {
  std::string name;
  int width = 0, height = 0;
  DepthKind depth_kind = DepthKind::kZ;
  double valid_fraction = 0;            // valid depth pixels but sky / all pixels
  double sky_fraction = 0;              // sky pixels (core/conventions.hpp) / all pixels
  double depth_min = 0, depth_max = 0;  // scene units, over valid pixels but sky
  // The depth noise the depth itself shows (scene/depth_noise_estimate.hpp), and the model
  // the manifest declares.
  DepthUncertainty estimated, declared;
};

// Loads every component's pixels (color, depth) and validates them; the first failure is
// returned as the error.
Result<std::vector<ComponentCheck>> check_scene(const Scene& scene);

// One line per component: "NAME  WxH  z  valid 97.31%  depth 1.2 .. 8.5 m", with
// "  sky 9.30%" after the valid part where the component has sky, and "  noise sigma 0.25% z"
// (or "1.5e-03 z^2") where the depth shows noise (estimated), "(declared 0.25% z)" after it
// where the manifest declares another model.
std::string format_check_line(const ComponentCheck& c, const std::string& units);

// Header-level summary (no pixels read): scene name, units, per component files, size,
// depth kind and scale, its depth uncertainty where it is not exact ("depth_uncertainty":
// {"sigma": [a, b, c], "step"}; text: a line "depth sigma a + b z + c z^2, step s" under the
// component's), camera (eyep, canonical P, axis, horizontal fov). A packed
// component's color and depth files are both its packed file.
Json describe_scene(const Scene& scene);
std::string format_description(const Json& description);

// A grid of the reference color images, each box-filtered to fit `thumb` x `thumb` pixels,
// ceil(sqrt(n)) per row, in manifest order, 4-pixel gaps on a dark gray ground. Linear RGB.
Result<Image> contact_sheet(const Scene& scene, int thumb = 256);

// The same sheet of image files, in the given order (rendered frames: ibr-info --sheet with
// --frames): ceil(sqrt(n)) columns, each read as ibr reads color (core/image.hpp) one at a
// time; a file that does not read is an error naming it.
Result<Image> images_sheet(std::span<const std::filesystem::path> files, int thumb = 256);

const char* depth_kind_name(DepthKind k);

}  // namespace ibr
