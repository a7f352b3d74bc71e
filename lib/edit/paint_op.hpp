// The drawing of ibr-paint as one library call (thesis §6.2, docs/design.md §6.8): drawing operations
// typed on a command line, the check that each lies in the display view, and the canvas they
// paint (mask image first, then the operations in order). The commit to the reference pixels
// is edit/paint.hpp's.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/result.hpp"
#include "raster/canvas.hpp"
#include "raster/paint_ops.hpp"
#include "state/state.hpp"

namespace ibr {

// The brush diameter, in display pixels, of ibr-paint and ibr-relight when none is given.
constexpr double kDefaultBrush = 15;
// The bucket's default tolerance: the largest sRGB channel difference to the seed color.
constexpr double kDefaultBucketTolerance = 0.05;

// One drawing operation from its command-line text: `option` is its name ("--stroke",
// "--box", ...), which becomes the op's `where`. Points are "x,y;x,y;..." (stroke: at least 1,
// line: exactly 2, polygon and shape: at least 3); box and ellipse 4 numbers (ellipse radii
// > 0); bucket and eyedrop "x,y". Errors name the option and the text.
Result<PaintOp> parse_paint_op(PaintOpKind kind, const std::string& option, const std::string& text,
                               bool outline);

// Refuses a command-line operation (its `where` starts with "--") that lies wholly outside
// `view` (a mistake, as it is for selections); operations from an ops file are not checked.
Status check_ops_in_view(const std::vector<PaintOp>& ops, const DisplayView& view);

// Paints the nonzero pixels of the image at `mask` (of the canvas' size) with `color`.
Status paint_mask(Canvas& canvas, const std::filesystem::path& mask, const glm::vec3& color);

// What one ibr-paint drawing asks for.
struct PaintDrawing {
  std::vector<PaintOp> ops;        // applied in order
  std::filesystem::path mask;      // "" or an image whose nonzero pixels are painted first
  glm::vec3 color{1.f, 0.f, 0.f};  // the color of ops without their own
  double brush = kDefaultBrush;    // the brush of ops without their own
};
// The canvas of `display` (the view's rendered colors, linear RGB) after `drawing`:
// check_ops_in_view, then the mask, then apply_paint_ops.
Result<Canvas> draw_paint(const Image& display, const DisplayView& view,
                          const PaintDrawing& drawing);

// The canvas' current colors as a 3-channel linear image of its size.
Image canvas_image(const Canvas& canvas);

}  // namespace ibr
