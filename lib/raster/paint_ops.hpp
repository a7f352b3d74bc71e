// The --ops file of ibr-paint: an ordered list of drawing events on a canvas
// (raster/canvas.hpp), read from JSON and applied in order.
#pragma once
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/json_io.hpp"
#include "core/result.hpp"
#include "raster/canvas.hpp"

namespace ibr {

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
