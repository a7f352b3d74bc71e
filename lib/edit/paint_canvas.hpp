// Painting in display space (thesis §6.2.1): the drawing events of the paint tools (box,
// ellipse, polygon, freehand shape, line, paintbrush, eraser, paint bucket, eyedropper) on a
// canvas holding the display's colors. Lines are the building block: a thin line is a
// Bresenham line, and a brush of diameter d paints a disc of diameter d at each end of a segment
// joined by the Bresenham lines between corresponding pixels of the two discs.
//
// Units: display pixels, continuous coordinates in the frame of core/conventions.hpp (pixel
// (i, j) covers [i, i+1) x [j, j+1), its center is (i + 0.5, j + 0.5)). Colors are linear RGB
// floats. Every drawing function clips to the canvas; coordinates must be finite (a segment
// with a non-finite coordinate draws nothing).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/image.hpp"
#include "core/json_io.hpp"
#include "core/result.hpp"

namespace ibr {

constexpr double kMaxBrush = 4096;                   // pixels of diameter
constexpr std::size_t kMaxStrokePoints = 1'000'000;  // points of one stroke, shape or polygon

// "#rrggbb" (sRGB bytes, either case, decoded with srgb_to_linear) or "r,g,b" (three linear
// values in 0..1). Anything else is an error naming the text and both accepted forms; a
// component above 1 (8-bit values such as "255,0,0" taken as linear) is an error suggesting
// the fix ("did you mean 1,0,0 (linear) or #ff0000 (sRGB)?"). The caller prefixes the option
// or field: "--color: ...".
Result<glm::vec3> parse_color(const std::string& text);

// The brush and point-count limits, as the tools check their command-line strokes: an error
// when brush is not in (0, kMaxBrush] or `xy` (x, y, x, y, ...) holds more than
// kMaxStrokePoints points or a non-finite value.
Status check_stroke(const std::vector<double>& xy, double brush);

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

// The pixels of the 8-connected Bresenham line between two pixels, both included, in order
// from (x0, y0): max(|x1 - x0|, |y1 - y0|) + 1 of them. It depends only on the difference of
// the ends, so the lines between corresponding pixels of two equal discs are translates.
std::vector<std::pair<int, int>> bresenham_line(int x0, int y0, int x1, int y1);

// The footprint of a brush stroke, 1 byte per display pixel (1 = touched), for every tool that
// acts on the pixels a stroke touches. `xy` is a polyline x0, y0, x1, y1, ...; one point is one
// disc. The disc of diameter `brush` at a point covers the pixels whose centers lie within
// brush / 2 of its center, which is the point snapped to the nearest pixel center when
// round(brush) is odd and to the nearest pixel corner when it is even (so a disc is always the
// same set of pixels, brush wide and high, and a brush of 1 is one pixel). Consecutive discs
// are joined by the Bresenham lines between corresponding pixels of the two (their Minkowski
// sum with the line between the snapped centers): no gaps at any angle. Brushes below 1 paint
// as 1, above kMaxBrush as kMaxBrush (check_stroke refuses both first). Cost: per segment,
// O(brush * (brush + length)) plus the pixels it covers.
std::vector<std::uint8_t> stroke_footprint(int width, int height, const std::vector<double>& xy,
                                           double brush);

// The line and paintbrush tools: paints the stroke's footprint with color c (painted = 1).
void paint_stroke(Canvas& canvas, const std::vector<double>& xy, double brush, const glm::vec3& c);
// The eraser: the same footprint gets its original colors back, painted = 0.
void erase_stroke(Canvas& canvas, const std::vector<double>& xy, double brush);

// Shapes, filled (outline_brush empty) or outlined with a brush of that diameter. Filled, a
// pixel is painted when its center is inside, the rule of edit/select.hpp's selections (the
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

// An ordered list of drawing events (the --ops file of ibr-paint), a JSON array of objects:
//   {"op": "stroke", "points": [[x, y], ...]}        paintbrush, 1 or more points
//   {"op": "line", "points": [[x0, y0], [x1, y1]]}   exactly 2 points
//   {"op": "box", "box": [x0, y0, x1, y1]}
//   {"op": "ellipse", "ellipse": [cx, cy, rx, ry]}
//   {"op": "polygon", "points": [...]}               3 or more points
//   {"op": "shape", "points": [...]}                 freehand closed, 3 or more points
//   {"op": "bucket", "at": [x, y], "tolerance": t}   tolerance >= 0, default 0
//   {"op": "eyedrop", "at": [x, y]}
//   {"op": "erase", "points": [...]}                 1 or more points
// Every op but eyedrop and erase takes "color" (parse_color's text); stroke, line, erase and
// the shapes take "brush" (diameter, in (0, 4096]); box, ellipse, polygon and shape take
// "outline" (true: stroke the outline with the brush; default false, filled). A color or brush
// given in an op stays current for the ops after it, as choosing one in a paint program does;
// eyedrop makes the picked color current. Errors name the source and the JSON path
// ("ops.json: [2].brush: must be > 0, got -1"): unknown ops and fields, wrong types, bad
// colors, too few or too many points, non-finite numbers, brushes out of range.
enum class PaintOpKind {
  kStroke,
  kLine,
  kBox,
  kEllipse,
  kPolygon,
  kShape,
  kBucket,
  kEyedrop,
  kErase
};

struct PaintOp {
  PaintOpKind kind = PaintOpKind::kStroke;
  // stroke, line, polygon, shape, erase: the points x0, y0, x1, y1, ...; box: x0, y0, x1, y1;
  // ellipse: cx, cy, rx, ry; bucket, eyedrop: x, y.
  std::vector<double> xy;
  std::optional<glm::vec3> color;
  std::optional<double> brush;
  bool outline = false;
  double tolerance = 0;  // bucket
  std::string where;     // "<source>: [k]", for errors found when applying it
};

Result<std::vector<PaintOp>> parse_paint_ops(const Json& j, const std::string& source);
// Reads with read_json_file (so malformed JSON is reported at its line and column).
Result<std::vector<PaintOp>> read_paint_ops(const std::filesystem::path& path);

// Applies the ops in order; `color` and `brush` are the current color and brush at the start
// (the command line's --color and --brush). Errors (a bucket or eyedrop outside the canvas, a
// brush out of range) name the op ("ops.json: [3]: ..."); the ops before it stay applied.
Status apply_paint_ops(Canvas& canvas, const std::vector<PaintOp>& ops, glm::vec3 color,
                       double brush);

}  // namespace ibr
