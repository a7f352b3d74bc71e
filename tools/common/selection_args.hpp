// The display-space selection options shared by ibr-cut, ibr-paint --erase-paint and
// ibr-relight (docs/design.md §9): --box, --ellipse, --polygon (repeatable), --mask, --scissors
// (repeatable), unioned. Shapes are parsed before any file is read, so malformed syntax is a
// usage error; a shape wholly outside the view is an error naming the view.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "edit/take.hpp"
#include "edit/view_ops.hpp"
#include "raster/scissors.hpp"
#include "raster/selection.hpp"
#include "state/state.hpp"
#include "state/workspace.hpp"

namespace ibr::tool {

struct SelectionArgs {
  std::vector<std::string> boxes, ellipses, polygons, scissors;
  std::string mask;
  std::vector<std::vector<double>> box, ellipse, polygon, seeds;  // parsed

  void add_to(CLI::App& app) {
    app.add_option("--box", boxes, "select the box x0,y0,x1,y1 (display pixels; repeatable)");
    app.add_option("--ellipse", ellipses, "select the ellipse cx,cy,rx,ry (repeatable)");
    app.add_option("--polygon", polygons, "select the polygon \"x,y;x,y;...\" (repeatable)");
    app.add_option("--mask", mask, "select the nonzero pixels of an image of the view's size");
    app.add_option("--scissors", scissors,
                   "intelligent scissors through seeds \"x,y;x,y;...\" on the rendered view, "
                   "closed back to the first (repeatable)");
  }
  bool given() const {
    return !boxes.empty() || !ellipses.empty() || !polygons.empty() || !mask.empty() ||
           !scissors.empty();
  }
  // The refusal of a selection that selects no pixel, naming what was given: "selection is
  // empty: --mask m.png selects no pixel" (a mask of zeros, a box between pixel centers).
  std::string empty_message() const {
    std::string given;
    auto add = [&](const std::string& option, const std::vector<std::string>& values) {
      for (const std::string& v : values) given += (given.empty() ? "" : ", ") + option + " " + v;
    };
    add("--box", boxes), add("--ellipse", ellipses), add("--polygon", polygons);
    if (!mask.empty()) add("--mask", {mask});
    add("--scissors", scissors);
    return "selection is empty: " + given +
           (given.find(", ") == std::string::npos ? " selects" : " select") + " no pixel";
  }
  // Parses the shapes; an error message (a usage error) or "".
  std::string parse() {
    for (const auto& t : boxes) {
      auto v = parse_numbers("--box", t, 4);
      if (!v) return v.error().message;
      box.push_back(*v);
    }
    for (const auto& t : ellipses) {
      auto v = parse_numbers("--ellipse", t, 4);
      if (!v) return v.error().message;
      if (!((*v)[2] > 0 && (*v)[3] > 0)) return "--ellipse: radii must be positive";
      ellipse.push_back(*v);
    }
    for (const auto& t : polygons) {
      auto v = parse_points("--polygon", t, 3);
      if (!v) return v.error().message;
      polygon.push_back(*v);
    }
    for (const auto& t : scissors) {
      auto v = parse_points("--scissors", t, 2);
      if (!v) return v.error().message;
      seeds.push_back(*v);
    }
    return "";
  }
  // The union over `view`; `shown` is the rendered view (its colors guide the scissors; only
  // read when --scissors is given).
  Result<Selection> build(const DisplayView& view, const Image& shown) const {
    const Camera& cam = view.camera;
    Selection sel{cam.width, cam.height,
                  std::vector<std::uint8_t>(std::size_t(cam.width) * cam.height, 0)};
    auto inside = [&](const std::string& what, const std::vector<double>& xy) -> Status {
      if (!outside(sel, xy)) return {};
      return std::unexpected(outside_view_error(what, cam.width, cam.height, view.name));
    };
    for (const auto& x : box) {
      IBR_CHECK(inside("--box", x));
      add_box(sel, x);
    }
    for (const auto& x : ellipse) {
      IBR_CHECK(inside("--ellipse", {x[0] - x[2], x[1] - x[3], x[0] + x[2], x[1] + x[3]}));
      add_ellipse(sel, x);
    }
    for (const auto& x : polygon) {
      IBR_CHECK(inside("--polygon", x));
      add_polygon(sel, x);
    }
    if (!mask.empty()) IBR_CHECK(add_mask_file(sel, mask));
    for (const auto& x : seeds) IBR_CHECK(inside("--scissors", x));
    for (const auto& x : seeds) add_scissors(sel, shown, x);
    return sel;
  }
};

// A --ref-mask NAME=PATH (checked for its '=' by the caller): the mask of reference NAME (or
// INDEX), the nonzero pixels of PATH, an image of the reference's size.
inline Result<RefMask> read_ref_mask(const Workspace& work, const std::string& spec) {
  const std::size_t eq = spec.find('=');
  const std::string name = spec.substr(0, eq), path = spec.substr(eq + 1);
  auto c = find_reference(work.state, name);
  if (!c) return fail_with("--ref-mask", c.error());
  const ComponentRef& cr = work.state.components[*c];
  Selection sel{cr.width, cr.height, std::vector<std::uint8_t>(std::size_t(cr.width) * cr.height)};
  IBR_CHECK(add_mask_file(sel, path, "reference \"" + cr.name + "\""));
  return RefMask{*c, std::move(sel.selected)};
}

}  // namespace ibr::tool
