// ibr-paint's drawing (edit/paint_op.hpp): command-line operations, their view check, the mask
// paint and the canvas they give.
#include "edit/paint_op.hpp"

#include "raster/selection.hpp"

namespace ibr {

Result<PaintOp> parse_paint_op(PaintOpKind kind, const std::string& option, const std::string& text,
                               bool outline) {
  std::size_t count = 0, min_points = 0;
  switch (kind) {
    case PaintOpKind::kBox:
    case PaintOpKind::kEllipse:
      count = 4;
      break;
    case PaintOpKind::kBucket:
    case PaintOpKind::kEyedrop:
      count = 2;
      break;
    case PaintOpKind::kLine:
      min_points = 2;
      break;
    case PaintOpKind::kPolygon:
    case PaintOpKind::kShape:
      min_points = 3;
      break;
    default:
      min_points = 1;
      break;
  }
  IBR_TRY(v, count ? parse_numbers(option, text, count) : parse_points(option, text, min_points));
  if (kind == PaintOpKind::kEllipse && !(v[2] > 0 && v[3] > 0))
    return fail(option + ": radii must be positive");
  PaintOp op;
  op.kind = kind;
  op.xy = std::move(v);
  op.outline = outline;
  op.where = option;
  return op;
}

Status check_ops_in_view(const std::vector<PaintOp>& ops, const DisplayView& view) {
  const Selection bounds{view.camera.width, view.camera.height, {}};
  for (const PaintOp& op : ops) {
    if (op.where.rfind("--", 0) != 0) continue;  // from the ops file
    std::vector<double> box = op.xy;
    if (op.kind == PaintOpKind::kEllipse)
      box = {op.xy[0] - op.xy[2], op.xy[1] - op.xy[3], op.xy[0] + op.xy[2], op.xy[1] + op.xy[3]};
    if (outside(bounds, box)) {
      return std::unexpected(outside_view_error(op.where, bounds.width, bounds.height, view.name));
    }
  }
  return {};
}

Status paint_mask(Canvas& canvas, const std::filesystem::path& mask, const glm::vec3& color) {
  Selection st{canvas.width, canvas.height, Mask(canvas.color.size(), 0)};
  IBR_CHECK(add_mask_file(st, mask));
  for (std::size_t p = 0; p < st.selected.size(); ++p) {
    if (st.selected[p]) canvas.color[p] = color, canvas.painted[p] = 1;
  }
  return {};
}

Result<Canvas> draw_paint(const Image& display, const DisplayView& view,
                          const PaintDrawing& drawing) {
  IBR_CHECK(check_ops_in_view(drawing.ops, view));
  Canvas canvas = make_canvas(display);
  if (!drawing.mask.empty()) IBR_CHECK(paint_mask(canvas, drawing.mask, drawing.color));
  IBR_CHECK(apply_paint_ops(canvas, drawing.ops, drawing.color, drawing.brush));
  return canvas;
}

Image canvas_image(const Canvas& canvas) {
  Image img(canvas.width, canvas.height, 3);
  for (std::size_t p = 0; p < canvas.color.size(); ++p) {
    for (int c = 0; c < 3; ++c) img.pixels[3 * p + c] = canvas.color[p][c];
  }
  return img;
}

}  // namespace ibr
