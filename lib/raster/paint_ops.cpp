// The ops file of ibr-paint (raster/paint_ops.hpp): parsing with JSON paths in the errors, and
// applying the ops in order with the canvas tools.
#include "raster/paint_ops.hpp"

#include <cstddef>

#include "raster/stroke.hpp"

namespace ibr {

Result<std::vector<PaintOp>> parse_paint_ops(const Json& j, const std::string& source) {
  struct Spec {
    const char* name;
    PaintOpKind kind;
    std::vector<std::string> fields;
  };
  static const std::vector<Spec> specs = {
      {"stroke", PaintOpKind::kStroke, {"op", "points", "brush", "color"}},
      {"line", PaintOpKind::kLine, {"op", "points", "brush", "color"}},
      {"box", PaintOpKind::kBox, {"op", "box", "outline", "brush", "color"}},
      {"ellipse", PaintOpKind::kEllipse, {"op", "ellipse", "outline", "brush", "color"}},
      {"polygon", PaintOpKind::kPolygon, {"op", "points", "outline", "brush", "color"}},
      {"shape", PaintOpKind::kShape, {"op", "points", "outline", "brush", "color"}},
      {"bucket", PaintOpKind::kBucket, {"op", "at", "tolerance", "color"}},
      {"eyedrop", PaintOpKind::kEyedrop, {"op", "at"}},
      {"erase", PaintOpKind::kErase, {"op", "points", "brush"}},
  };
  try {
    JsonField root(j, source, "");
    std::vector<PaintOp> ops;
    for (std::size_t k = 0; k < root.size(); ++k) {
      const JsonField f = root.at(k);
      f.require_object();
      const JsonField name = f.at("op");
      const std::string op_name = name.string();
      const Spec* spec = nullptr;
      for (const Spec& s : specs) spec = op_name == s.name ? &s : spec;
      if (!spec) {
        name.error("unknown op \"" + op_name +
                   "\" (expected stroke, line, box, ellipse, polygon, shape, bucket, eyedrop or "
                   "erase)");
      }
      f.allow_only(spec->fields);
      PaintOp op;
      op.kind = spec->kind;
      op.where = f.where();
      switch (op.kind) {
        case PaintOpKind::kBox:
          op.xy = f.at("box").numbers(4);
          break;
        case PaintOpKind::kEllipse: {
          const JsonField e = f.at("ellipse");
          op.xy = e.numbers(4);
          if (!(op.xy[2] > 0 && op.xy[3] > 0)) e.error("the radii rx, ry must be > 0");
          break;
        }
        case PaintOpKind::kBucket:
        case PaintOpKind::kEyedrop:
          op.xy = f.at("at").numbers(2);
          break;
        default: {
          const JsonField pts = f.at("points");
          const std::size_t n = pts.size();
          const std::size_t min_points =
              op.kind == PaintOpKind::kPolygon || op.kind == PaintOpKind::kShape ? 3
              : op.kind == PaintOpKind::kLine                                    ? 2
                                                                                 : 1;
          if (op.kind == PaintOpKind::kLine && n != 2)
            pts.error("a line needs exactly 2 points, got " + std::to_string(n));
          if (n < min_points) {
            pts.error("needs at least " + std::to_string(min_points) + " point" +
                      (min_points > 1 ? "s" : "") + ", got " + std::to_string(n));
          }
          if (n > kMaxStrokePoints) {
            pts.error(std::to_string(n) + " points, more than " + std::to_string(kMaxStrokePoints));
          }
          op.xy.reserve(2 * n);
          for (std::size_t q = 0; q < n; ++q) {
            const std::vector<double> p = pts.at(q).numbers(2);
            op.xy.insert(op.xy.end(), p.begin(), p.end());
          }
        }
      }
      if (auto b = f.find("brush")) {
        const double v = b->number();
        if (const std::string p = brush_problem(v); !p.empty()) b->error(p);
        op.brush = v;
      }
      if (auto c = f.find("color")) {
        auto color = parse_color(c->string());
        if (!color) c->error(color.error().message);
        op.color = *color;
      }
      if (auto o = f.find("outline")) {
        if (!o->json().is_boolean()) o->error("expected true or false");
        op.outline = o->json().get<bool>();
      }
      if (auto t = f.find("tolerance")) {
        op.tolerance = t->number();
        if (!(op.tolerance >= 0)) t->error("must be >= 0, got " + number_text(op.tolerance));
      }
      ops.push_back(std::move(op));
    }
    return ops;
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

Result<std::vector<PaintOp>> read_paint_ops(const std::filesystem::path& path) {
  IBR_TRY(j, read_json_file(path));
  return parse_paint_ops(j, path == "-" ? "standard input" : path.string());
}

namespace {

// Where an op's "at" is: "ops.json: [3].at", or the command-line option itself ("--bucket").
std::string at_field(const std::string& where) {
  return where.rfind("--", 0) == 0 ? where : where + ".at";
}

}  // namespace

Status apply_paint_ops(Canvas& canvas, const std::vector<PaintOp>& ops, glm::vec3 color,
                       double brush) {
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const PaintOp& op = ops[k];
    const std::string where = op.where.empty() ? "ops[" + std::to_string(k) + "]" : op.where;
    if (op.color) color = *op.color;
    if (op.brush) brush = *op.brush;
    const std::size_t want = op.kind == PaintOpKind::kBox || op.kind == PaintOpKind::kEllipse ? 4
                             : op.kind == PaintOpKind::kBucket || op.kind == PaintOpKind::kEyedrop
                                 ? 2
                                 : 0;
    if (want ? op.xy.size() != want : op.xy.size() < 2) {
      return fail(where + ": expected " + (want ? std::to_string(want) + " numbers" : "points") +
                  ", got " + std::to_string(op.xy.size()) + " numbers");
    }
    const bool brushed = op.outline || op.kind == PaintOpKind::kStroke ||
                         op.kind == PaintOpKind::kLine || op.kind == PaintOpKind::kErase;
    if (brushed) {
      const std::vector<double> none;
      const bool points = want == 0;
      if (auto s = check_stroke(points ? op.xy : none, brush); !s)
        return fail_with(where, s.error());
    }
    const std::optional<double> outline =
        op.outline ? std::optional<double>(brush) : std::optional<double>();
    switch (op.kind) {
      case PaintOpKind::kStroke:
      case PaintOpKind::kLine:
        paint_stroke(canvas, op.xy, brush, color);
        break;
      case PaintOpKind::kErase:
        erase_stroke(canvas, op.xy, brush);
        break;
      case PaintOpKind::kBox:
        paint_box(canvas, op.xy, color, outline);
        break;
      case PaintOpKind::kEllipse:
        paint_ellipse(canvas, op.xy, color, outline);
        break;
      case PaintOpKind::kPolygon:
      case PaintOpKind::kShape:
        paint_polygon(canvas, op.xy, color, outline);
        break;
      case PaintOpKind::kBucket:
        if (!(op.tolerance >= 0))
          return fail(where + ".tolerance: must be >= 0, got " + number_text(op.tolerance));
        if (auto s = paint_bucket(canvas, op.xy[0], op.xy[1], op.tolerance, color); !s)
          return fail_with(at_field(where), s.error());
        break;
      case PaintOpKind::kEyedrop: {
        auto c = eyedrop(canvas, op.xy[0], op.xy[1]);
        if (!c) return fail_with(at_field(where), c.error());
        color = *c;
        break;
      }
    }
  }
  return {};
}

}  // namespace ibr
