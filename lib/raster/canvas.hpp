// Painting in display space (thesis §6.2.1): the drawing events of the paint tools (box,
// ellipse, polygon, freehand shape, line, paintbrush, eraser, paint bucket, eyedropper) on a
// canvas holding the display's colors. Lines are the building block (raster/stroke.hpp): a thin
// line is a Bresenham line, and a brush of diameter d paints a disc of diameter d at each end of
// a segment joined by the Bresenham lines between corresponding pixels of the two discs.
//
// Units: display pixels, continuous coordinates in the frame of core/conventions.hpp (pixel
// (i, j) covers [i, i+1) x [j, j+1), its center is (i + 0.5, j + 0.5)). Colors are linear RGB
// floats. Every drawing function clips to the canvas; coordinates must be finite (a segment
// with a non-finite coordinate draws nothing).
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/result.hpp"
#include "raster/stroke.hpp"

namespace ibr {

// "#rrggbb" (sRGB bytes, either case, decoded with srgb_to_linear) or "r,g,b" (three linear
// values in 0..1). Anything else is an error naming the text and both accepted forms; a
// component above 1 (8-bit values such as "255,0,0" taken as linear) is an error suggesting
// the fix ("did you mean 1,0,0 (linear) or #ff0000 (sRGB)?"). The caller prefixes the option
// or field: "--color: ...".
Result<glm::vec3> parse_color(const std::string& text);

struct Canvas {
  int width = 0, height = 0;
  std::vector<glm::vec3> original;    // the display before painting (linear RGB), per pixel
  std::vector<glm::vec3> color;       // current colors
  std::vector<std::uint8_t> painted;  // 1 where paint is (the eraser clears it)
  std::size_t index(int i, int j) const { return std::size_t(j) * width + i; }
};

// A canvas over a display render: RGB of a 3- or 4-channel linear float image (alpha ignored;
// a 1- or 2-channel image is gray), nothing painted.
Canvas make_canvas(const Image& display);

// The line and paintbrush tools: paints the stroke's footprint with color c (painted = 1).
void paint_stroke(Canvas& canvas, const std::vector<double>& xy, double brush, const glm::vec3& c);
// The eraser: the same footprint gets its original colors back, painted = 0.
void erase_stroke(Canvas& canvas, const std::vector<double>& xy, double brush);

// Shapes, filled (outline_brush empty) or outlined with a brush of that diameter. Filled, a
// pixel is painted when its center is inside, the rule of raster/selection.hpp's selections (the
// same pixels add_box, add_ellipse and add_polygon select); outlined, the boundary is stroked
// as a closed polyline through the corners, or 16 or more points of the ellipse spaced so the
// chords stray from it by at most a quarter pixel.
//   box      x0, y0, x1, y1 (corners, any order)
//   ellipse  cx, cy, rx, ry (axis-aligned, rx, ry > 0; otherwise nothing is drawn)
//   polygon  x0, y0, x1, y1, ... (closed, at least 3 points, even-odd rule); also the freehand
//            closed "shape"
void paint_box(Canvas& canvas, const std::vector<double>& box, const glm::vec3& c,
               std::optional<double> outline_brush = std::nullopt);
void paint_ellipse(Canvas& canvas, const std::vector<double>& ellipse, const glm::vec3& c,
                   std::optional<double> outline_brush = std::nullopt);
void paint_polygon(Canvas& canvas, const std::vector<double>& xy, const glm::vec3& c,
                   std::optional<double> outline_brush = std::nullopt);

// The paint bucket: a 4-connected flood fill from the pixel containing (x, y) over the pixels
// whose current color differs from the seed pixel's current color by at most `tolerance` in
// every channel, compared sRGB-encoded (linear_to_srgb, so in 0..1 and clamped there, as an
// image editor's threshold reads); they get color c and painted = 1. A closed painted outline
// (8-connected suffices) whose color differs from the seed's by more than the tolerance stops
// it. Iterative, O(pixels). Errors: (x, y) outside the canvas, tolerance negative or NaN.
Status paint_bucket(Canvas& canvas, double x, double y, double tolerance, const glm::vec3& c);

// The eyedropper: the current color of the pixel containing (x, y); an error outside.
Result<glm::vec3> eyedrop(const Canvas& canvas, double x, double y);

}  // namespace ibr
