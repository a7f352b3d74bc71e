// ibr-paint's drawing (thesis §6.2, edit/paint_op.hpp): its options, their checks, and the
// PaintDrawing they ask for (or, with --erase-paint, the selection whose paint is removed).
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <tuple>
#include <vector>

#include "common/selection_args.hpp"
#include "common/tool.hpp"
#include "edit/paint_op.hpp"

namespace ibr::tool {

struct PaintArgs {
  std::string color_text = "#ff0000", ops_path, eyedrop_at, bucket_at;
  std::string stencil;  // --stencil: the deprecated spelling of --mask
  std::vector<std::string> strokes, lines, shapes;
  double brush = kDefaultBrush, bucket_tolerance = kDefaultBucketTolerance;
  bool outline = false, erase = false;
  SelectionArgs select;  // shapes to paint, or with --erase-paint the selection
  PaintDrawing drawing;  // build(): what to draw

  void add_to(CLI::App& app) {
    app.add_option("--color", color_text,
                   "paint color: #rrggbb (sRGB) or r,g,b (linear floats); default #ff0000");
    app.add_option("--brush", brush, "brush diameter in display pixels (default 15)");
    app.add_option("--stroke", strokes, "paintbrush polyline \"x,y;x,y;...\" (repeatable)");
    app.add_option("--line", lines, "line \"x0,y0;x1,y1\" drawn with the brush (repeatable)");
    app.add_option("--box", select.boxes, "box x0,y0,x1,y1, filled (repeatable)");
    app.add_option("--ellipse", select.ellipses, "ellipse cx,cy,rx,ry, filled (repeatable)");
    app.add_option("--polygon", select.polygons, "polygon \"x,y;x,y;...\", filled (repeatable)");
    app.add_option("--shape", shapes, "freehand closed shape \"x,y;x,y;...\", filled (repeatable)");
    app.add_flag("--outline", outline, "draw the box, ellipse, polygon and shape outlines only");
    app.add_option("--stencil", stencil, "deprecated spelling of --mask");
    app.add_option("--bucket", bucket_at, "flood fill from x,y on the display image");
    app.add_option("--bucket-tolerance", bucket_tolerance,
                   "bucket: largest sRGB channel difference to the seed color (default 0.05)");
    app.add_option("--eyedrop", eyedrop_at, "take the paint color from the display at x,y");
    app.add_option("--ops", ops_path, "an ordered list of drawing operations (JSON; see man page)");
    app.add_flag("--erase-paint", erase,
                 "remove the paint under a selection (--box, --ellipse, --polygon, --mask, "
                 "--scissors): the original colors come back");
    app.add_option("--mask", select.mask,
                   "the nonzero pixels of an image of the view's size: painted (applied first), "
                   "or with --erase-paint selected");
    app.add_option("--scissors", select.scissors,
                   "--erase-paint: intelligent scissors through seeds \"x,y;x,y;...\"");
  }

  // Checks the options and builds `drawing` (or parses the --erase-paint selection); reads the
  // --ops file. `reads_stdin`: -i reads standard input. Returns -1 when all is well, else the
  // exit status (the line printed): 2 for usage, 1 for bad values, as in an ops file.
  int build(const std::string& tool, bool reads_stdin, bool saves_canvas) {
    auto usage = [&](const std::string& m) { return usage_error(tool, m); };
    if (!stencil.empty()) {
      if (!select.mask.empty()) return usage("give --mask or --stencil, not both");
      std::cerr << tool << ": warning: --stencil is deprecated; use --mask\n";
      select.mask = stencil;
    }
    // The drawing, in the documented order: mask, eyedrop, strokes, lines, boxes, ellipses,
    // polygons, shapes, bucket; then the --ops file. The first malformed one is the error.
    if (erase) {
      if (!strokes.empty() || !lines.empty() || !shapes.empty() || !bucket_at.empty() ||
          !eyedrop_at.empty() || !ops_path.empty())
        return usage("--erase-paint takes a selection, not drawing operations");
      if (!select.given())
        return usage(
            "--erase-paint needs a selection: --box, --ellipse, --polygon, --mask or "
            "--scissors");
      if (std::string e = select.parse(); !e.empty()) return usage(e);
    } else {
      if (!select.scissors.empty()) return usage("--scissors selects for --erase-paint");
      using K = PaintOpKind;
      std::vector<std::tuple<K, const char*, std::vector<std::string>>> given = {
          {K::kEyedrop, "--eyedrop", {}},
          {K::kStroke, "--stroke", strokes},
          {K::kLine, "--line", lines},
          {K::kBox, "--box", select.boxes},
          {K::kEllipse, "--ellipse", select.ellipses},
          {K::kPolygon, "--polygon", select.polygons},
          {K::kShape, "--shape", shapes},
          {K::kBucket, "--bucket", {}}};
      if (!eyedrop_at.empty()) std::get<2>(given.front()).push_back(eyedrop_at);
      if (!bucket_at.empty()) std::get<2>(given.back()).push_back(bucket_at);
      for (const auto& [kind, option, texts] : given) {
        for (const std::string& text : texts) {
          auto op = parse_paint_op(kind, option, text, outline);
          if (!op) return usage(op.error().message);
          if (kind == K::kBucket) op->tolerance = bucket_tolerance;
          drawing.ops.push_back(std::move(*op));
        }
      }
      if (drawing.ops.empty() && ops_path.empty() && select.mask.empty())
        return usage(
            "give drawing operations (--stroke, --line, --box, ..., --mask, --ops) or "
            "--erase-paint with a selection");
      drawing.mask = select.mask;
    }
    if (erase && saves_canvas) return usage("--save-canvas goes with drawing, not --erase-paint");
    if (reads_stdin && ops_path == "-")
      return usage("-i and --ops cannot both read standard input");
    auto color = parse_color(color_text);
    if (!color) return usage("--color: " + color.error().message);
    drawing.color = *color, drawing.brush = brush;
    if (!(brush > 0 && brush <= kMaxBrush)) return usage("--brush must be in (0, 4096] pixels");
    if (!(bucket_tolerance >= 0 && bucket_tolerance <= 1))
      return usage("--bucket-tolerance must be in [0, 1]");
    if (!ops_path.empty()) {
      auto file = read_paint_ops(ops_path);
      if (!file) return report(tool, file.error());
      drawing.ops.insert(drawing.ops.end(), file->begin(), file->end());
    }
    return -1;
  }
};

}  // namespace ibr::tool
