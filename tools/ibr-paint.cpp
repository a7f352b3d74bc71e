// ibr-paint: paint on surfaces in display space and commit the paint to every reference pixel
// seen under it (thesis §6.2, DESIGN §6.8); --erase-paint removes paint under a selection.
#include <chrono>
#include <iostream>

#include "common/selection_args.hpp"
#include "common/shown_view.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/paint.hpp"
#include "raster/paint_ops.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-paint";
  CLI::App app{"Paint on surfaces in a display view; the paint holds from every view.", tool};
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  std::string scene_path, state_path, output, view, color_text = "#ff0000", ops_path, canvas_path;
  std::string eyedrop_at, bucket_at, stencil;
  std::vector<std::string> strokes, lines, shapes;
  double brush = 5, bucket_tolerance = 0.05, tolerance = ibr::kDefaultTolerance;
  bool outline = false, erase = false, stats = false;
  ibr::tool::SelectionArgs select;  // shapes to paint, or with --erase-paint the selection
  app.add_option("-s,--scene", scene_path, "scene manifest")->required();
  app.add_option("-i,--state", state_path, "input state ('-' = stdin); default: the initial state");
  app.add_option("-o,--output", output, "output state ('-' = stdout)")->required();
  app.add_option("--view", view, "display view painted in (default: the active one)");
  app.add_option("--color", color_text,
                 "paint color: #rrggbb (sRGB) or r,g,b (linear floats); default #ff0000");
  app.add_option("--brush", brush, "brush diameter in display pixels (default 5)");
  app.add_option("--stroke", strokes, "paintbrush polyline \"x,y;x,y;...\" (repeatable)");
  app.add_option("--line", lines, "line \"x0,y0;x1,y1\" drawn with the brush (repeatable)");
  app.add_option("--box", select.boxes, "box x0,y0,x1,y1, filled (repeatable)");
  app.add_option("--ellipse", select.ellipses, "ellipse cx,cy,rx,ry, filled (repeatable)");
  app.add_option("--polygon", select.polygons, "polygon \"x,y;x,y;...\", filled (repeatable)");
  app.add_option("--shape", shapes, "freehand closed shape \"x,y;x,y;...\", filled (repeatable)");
  app.add_flag("--outline", outline, "draw the box, ellipse, polygon and shape outlines only");
  app.add_option("--stencil", stencil,
                 "paint the nonzero pixels of an image of the view's size (applied first)");
  app.add_option("--bucket", bucket_at, "flood fill from x,y on the display image");
  app.add_option("--bucket-tolerance", bucket_tolerance,
                 "bucket: largest sRGB channel difference to the seed color (default 0.05)");
  app.add_option("--eyedrop", eyedrop_at, "take the paint color from the display at x,y");
  app.add_option("--ops", ops_path, "an ordered list of drawing operations (JSON; see man page)");
  app.add_flag("--erase-paint", erase,
               "remove the paint under a selection (--box, --ellipse, --polygon, --mask, "
               "--scissors): the original colors come back");
  app.add_option("--mask", select.mask,
                 "--erase-paint: select the nonzero pixels of an image of the view's size");
  app.add_option("--scissors", select.scissors,
                 "--erase-paint: intelligent scissors through seeds \"x,y;x,y;...\"");
  app.add_option("--tolerance", tolerance,
                 "relative depth tolerance of a hit, plus the local depth slope (default 0.01)")
      ->check(ibr::tool::positive_finite());
  app.add_option("--save-canvas", canvas_path, "write the painted display as a PNG");
  app.add_flag("--stats", stats, "print counters and milliseconds as one JSON object on stderr");
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  auto usage = [&](const std::string& m) { return ibr::tool::usage_error(tool, m); };
  auto error = [&](const std::string& m) { return ibr::tool::report(tool, ibr::Error{m}); };

  // The drawing, in the documented order: stencil, eyedrop, strokes, lines, boxes, ellipses,
  // polygons, shapes, bucket; then the --ops file.
  std::vector<ibr::PaintOp> ops;
  auto add = [&](ibr::PaintOpKind kind, const std::string& opt, const std::string& text,
                 std::size_t count, std::size_t min_points) -> std::string {
    auto v =
        count ? ibr::parse_numbers(opt, text, count) : ibr::parse_points(opt, text, min_points);
    if (!v) return v.error().message;
    if (kind == ibr::PaintOpKind::kEllipse && !((*v)[2] > 0 && (*v)[3] > 0))
      return "--ellipse: radii must be positive";
    ibr::PaintOp op;
    op.kind = kind;
    op.xy = *v;
    op.outline = outline;
    op.where = opt;
    ops.push_back(std::move(op));
    return "";
  };
  std::string bad;
  if (erase) {
    if (!strokes.empty() || !lines.empty() || !shapes.empty() || !bucket_at.empty() ||
        !eyedrop_at.empty() || !ops_path.empty() || !stencil.empty())
      return usage("--erase-paint takes a selection, not drawing operations");
    if (!select.given())
      return usage(
          "--erase-paint needs a selection: --box, --ellipse, --polygon, --mask or "
          "--scissors");
    if (std::string e = select.parse(); !e.empty()) return usage(e);
  } else {
    if (!select.mask.empty() || !select.scissors.empty())
      return usage("--mask and --scissors select for --erase-paint");
    if (!eyedrop_at.empty()) bad += add(ibr::PaintOpKind::kEyedrop, "--eyedrop", eyedrop_at, 2, 0);
    for (const auto& t : strokes) bad += add(ibr::PaintOpKind::kStroke, "--stroke", t, 0, 1);
    for (const auto& t : lines) bad += add(ibr::PaintOpKind::kLine, "--line", t, 0, 2);
    for (const auto& t : select.boxes) bad += add(ibr::PaintOpKind::kBox, "--box", t, 4, 0);
    for (const auto& t : select.ellipses)
      bad += add(ibr::PaintOpKind::kEllipse, "--ellipse", t, 4, 0);
    for (const auto& t : select.polygons)
      bad += add(ibr::PaintOpKind::kPolygon, "--polygon", t, 0, 3);
    for (const auto& t : shapes) bad += add(ibr::PaintOpKind::kShape, "--shape", t, 0, 3);
    if (!bucket_at.empty()) {
      bad += add(ibr::PaintOpKind::kBucket, "--bucket", bucket_at, 2, 0);
      if (bad.empty()) ops.back().tolerance = bucket_tolerance;
    }
    if (!bad.empty()) return usage(bad);
    if (ops.empty() && ops_path.empty() && stencil.empty())
      return usage(
          "give drawing operations (--stroke, --line, --box, ..., --stencil, --ops) or "
          "--erase-paint with a selection");
  }
  if (erase && !canvas_path.empty())
    return usage("--save-canvas goes with drawing, not --erase-paint");
  if (state_path == "-" && ops_path == "-")
    return usage("-i and --ops cannot both read standard input");
  // Bad values are data errors (exit 1), as they are in an ops file.
  auto color = ibr::parse_color(color_text);
  if (!color) return error("--color: " + color.error().message);
  if (!(brush > 0 && brush <= 4096)) return error("--brush must be in (0, 4096] pixels");
  if (!(bucket_tolerance >= 0 && bucket_tolerance <= 1))
    return error("--bucket-tolerance must be in [0, 1]");
  if (!ops_path.empty()) {
    auto file = ibr::read_paint_ops(ops_path);
    if (!file) return ibr::tool::report(tool, file.error());
    ops.insert(ops.end(), file->begin(), file->end());
  }
  if (!canvas_path.empty() && std::filesystem::path(canvas_path).extension() != ".png")
    return usage("--save-canvas must end in .png");
  for (const std::string& out : {output, canvas_path}) {
    if (out.empty()) continue;
    if (auto w = ibr::check_writable_target(out); !w) return ibr::tool::report(tool, w.error());
  }

  auto opened = ibr::tool::open_and_render(scene_path, state_path, view);
  if (!opened) return ibr::tool::report(tool, opened.error());
  ibr::tool::ShownView& o = **opened;
  ibr::State& state = o.work.state;
  auto t1 = std::chrono::steady_clock::now();
  ibr::Selection sel;
  ibr::Canvas canvas;
  if (erase) {
    auto s = select.build(*o.view, o.shown.color);
    if (!s) return ibr::tool::report(tool, s.error());
    sel = std::move(*s);
  } else {
    // A command-line shape wholly outside the view is a mistake, as it is for selections.
    ibr::Selection bounds{o.view->camera.width, o.view->camera.height, {}};
    for (const ibr::PaintOp& op : ops) {
      if (op.where.rfind("--", 0) != 0) continue;  // from the ops file
      std::vector<double> box = op.xy;
      if (op.kind == ibr::PaintOpKind::kEllipse)
        box = {op.xy[0] - op.xy[2], op.xy[1] - op.xy[3], op.xy[0] + op.xy[2], op.xy[1] + op.xy[3]};
      if (ibr::outside(bounds, box)) {
        return error(op.where + " lies outside the " + std::to_string(bounds.width) + "x" +
                     std::to_string(bounds.height) + " display view \"" + o.view->name + "\"");
      }
    }
    canvas = ibr::make_canvas(o.shown.color);
    if (!stencil.empty()) {
      ibr::Selection st{canvas.width, canvas.height, ibr::Mask(canvas.color.size(), 0)};
      if (auto s = ibr::add_mask_file(st, stencil); !s) return ibr::tool::report(tool, s.error());
      for (std::size_t p = 0; p < st.selected.size(); ++p) {
        if (st.selected[p]) canvas.color[p] = *color, canvas.painted[p] = 1;
      }
    }
    if (auto s = ibr::apply_paint_ops(canvas, ops, *color, brush); !s)
      return ibr::tool::report(tool, s.error());
    sel = {canvas.width, canvas.height, canvas.painted};
  }
  const double ms_draw = ibr::tool::ms_since(t1);
  t1 = std::chrono::steady_clock::now();
  auto hits = ibr::classify_against(state, o.list, *o.view, sel, tolerance, o.shown.z, !erase);
  if (!hits) return ibr::tool::report(tool, hits.error());
  if (erase) {
    ibr::erase_paint(state, *hits);
  } else {
    ibr::commit_paint(state, *hits, canvas.color);
  }
  const double ms_commit = ibr::tool::ms_since(t1);
  if (!canvas_path.empty()) {
    ibr::Image img(canvas.width, canvas.height, 3);
    for (std::size_t p = 0; p < canvas.color.size(); ++p) {
      for (int c = 0; c < 3; ++c) img.pixels[3 * p + c] = canvas.color[p][c];
    }
    if (auto w = ibr::write_image(canvas_path, img); !w) return ibr::tool::report(tool, w.error());
  }
  t1 = std::chrono::steady_clock::now();
  if (auto w = ibr::write_state(output, state); !w) return ibr::tool::report(tool, w.error());
  if (stats) {
    std::cerr << ibr::Json{{"selected_pixels", sel.count()},
                           {"pixels_tested", hits->pixels_tested},
                           {"hits", hits->count},
                           {"triangles_drawn", o.shown.stats.triangles_drawn},
                           {"ms",
                            {{"load", o.ms_load},
                             {"render", o.ms_render},
                             {"draw", ms_draw},
                             {"commit", ms_commit},
                             {"write", ibr::tool::ms_since(t1)}}}}
                     .dump()
              << "\n";
  }
  return ibr::tool::kOk;
}
