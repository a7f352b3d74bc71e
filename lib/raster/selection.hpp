// Selections in display space (thesis §5.1, docs/design.md §6.2): a mask over the display view's
// pixels, the union of any number of shapes. Coordinates are display pixels in the frame of
// core/conventions.hpp; a pixel is selected when its center (i + 0.5, j + 0.5) is inside.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/result.hpp"

namespace ibr {

struct Selection {
  int width = 0, height = 0;
  std::vector<std::uint8_t> selected;  // width * height, nonzero = selected
  std::size_t count() const;
};

// Shape syntax (what the tools' --box, --ellipse, --polygon take); malformed text is an
// error whose message starts with the option name.
//   box      "x0,y0,x1,y1"        corners, any order
//   ellipse  "cx,cy,rx,ry"        axis-aligned, rx, ry > 0
//   polygon  "x,y;x,y;x,y[;...]"  at least 3 points, even-odd rule
Result<std::vector<double>> parse_numbers(const std::string& option, const std::string& text,
                                          std::size_t count);
Result<std::vector<double>> parse_points(const std::string& option, const std::string& text,
                                         std::size_t min_points);

void add_box(Selection& s, const std::vector<double>& box);
void add_ellipse(Selection& s, const std::vector<double>& ellipse);
// x0, y0, x1, y1, ...: raster/polygon_fill.hpp's fill (even-odd on pixel centers).
void add_polygon(Selection& s, const std::vector<double>& xy);
// A one-pixel-wide polyline (thesis §5.6's scalpel): every pixel a segment passes through,
// sampled at quarter-pixel steps along it.
void add_polyline(Selection& s, const std::vector<double>& xy);
// A mask image of the display's size: any nonzero color channel selects (alpha does not).
// Another size is an error: "m.png: mask is 64x48, <target> is 320x240".
Status add_mask_file(Selection& s, const std::filesystem::path& path,
                     const std::string& target = "the display view");

// True when the shape's bounding box misses the display entirely (a likely mistake: the
// tools refuse it with outside_view_error).
bool outside(const Selection& s, const std::vector<double>& xy);

// The one wording of that refusal, for a shape or point `what` (an option name, or one with
// its value) that misses the width x height display view `view`:
// `<what> lies outside the 160x120 display view "main"`.
Error outside_view_error(const std::string& what, int width, int height, const std::string& view);

// Writes the selection as an 8-bit gray PNG (255 = selected).
Status save_selection(const std::filesystem::path& path, const Selection& s);

}  // namespace ibr
