// ibr-cut: cut (or copy) what a display-space selection hits to the clipboard
// (thesis §5.3-5.5, DESIGN §6.2-6.4).
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/scissors.hpp"
#include "edit/select.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-cut";
  CLI::App app{"Cut or copy the pixels a display-space selection hits to the clipboard.", tool};
  ibr::tool::add_version(app);
  std::string scene_path, state_path, output, view, mask_path, save_path;
  std::vector<std::string> boxes, ellipses, polygons, scissors;
  bool copy = false, more = false, allow_empty = false, stats = false;
  double tolerance = ibr::kDefaultTolerance;
  app.add_option("-s,--scene", scene_path, "scene manifest")->required();
  app.add_option("-i,--state", state_path, "input state ('-' = stdin); default: the initial state");
  app.add_option("-o,--output", output, "output state ('-' = stdout)")->required();
  app.add_option("--view", view,
                 "display view the selection is drawn in (default: the active one)");
  app.add_option("--box", boxes, "select the box x0,y0,x1,y1 (display pixels; repeatable)");
  app.add_option("--ellipse", ellipses, "select the ellipse cx,cy,rx,ry (repeatable)");
  app.add_option("--polygon", polygons, "select the polygon \"x,y;x,y;...\" (repeatable)");
  app.add_option("--mask", mask_path, "select the nonzero pixels of an image of the view's size");
  app.add_option("--scissors", scissors,
                 "intelligent scissors through seeds \"x,y;x,y;...\" on the rendered view, "
                 "closed back to the first (repeatable)");
  app.add_flag("--copy", copy, "copy to the clipboard; the active layer keeps its pixels");
  app.add_flag("--more", more, "add to the clipboard instead of replacing it");
  app.add_option("--tolerance", tolerance,
                 "relative depth tolerance of a hit, plus the local depth slope (default 0.01)")
      ->check(ibr::tool::positive_finite());
  app.add_flag("--allow-empty", allow_empty, "an empty selection or no hit is not an error");
  app.add_option("--save-selection", save_path, "write the display-space selection as a PNG");
  app.add_flag("--stats", stats, "print counters as one JSON object on stderr");
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  if (boxes.empty() && ellipses.empty() && polygons.empty() && mask_path.empty() &&
      scissors.empty()) {
    return ibr::tool::usage_error(
        tool, "give a selection: --box, --ellipse, --polygon, --mask or --scissors");
  }
  // Shapes are parsed before any file is read: malformed syntax is a usage error.
  std::vector<std::vector<double>> b, e, p;
  for (const auto& t : boxes) {
    auto v = ibr::parse_numbers("--box", t, 4);
    if (!v) return ibr::tool::usage_error(tool, v.error().message);
    b.push_back(*v);
  }
  for (const auto& t : ellipses) {
    auto v = ibr::parse_numbers("--ellipse", t, 4);
    if (!v || !((*v)[2] > 0 && (*v)[3] > 0)) {
      return ibr::tool::usage_error(tool,
                                    v ? "--ellipse: radii must be positive" : v.error().message);
    }
    e.push_back(*v);
  }
  for (const auto& t : polygons) {
    auto v = ibr::parse_points("--polygon", t, 3);
    if (!v) return ibr::tool::usage_error(tool, v.error().message);
    p.push_back(*v);
  }
  std::vector<std::vector<double>> sc;
  for (const auto& t : scissors) {
    auto v = ibr::parse_points("--scissors", t, 2);
    if (!v) return ibr::tool::usage_error(tool, v.error().message);
    sc.push_back(*v);
  }
  if (!save_path.empty() && std::filesystem::path(save_path).extension() != ".png") {
    return ibr::tool::usage_error(tool, "--save-selection must end in .png");
  }
  for (const std::string& out : {output, save_path}) {
    if (out.empty()) continue;
    if (auto w = ibr::check_writable_target(out); !w) return ibr::tool::report(tool, w.error());
  }

  auto loaded = ibr::open_workspace(scene_path, state_path);
  if (!loaded) return ibr::tool::report(tool, loaded.error());
  auto& [scenes, state] = *loaded;
  auto v = ibr::find_view(state, view);
  if (!v) return ibr::tool::report(tool, v.error());
  const ibr::Camera& cam = (*v)->camera;
  ibr::Selection sel{cam.width, cam.height,
                     std::vector<std::uint8_t>(std::size_t(cam.width) * cam.height, 0)};
  auto check_inside = [&](const std::string& what, const std::vector<double>& xy) -> int {
    if (!ibr::outside(sel, xy)) return -1;
    return ibr::tool::report(
        tool, ibr::Error{what + " lies outside the " + std::to_string(cam.width) + "x" +
                         std::to_string(cam.height) + " display view \"" + (*v)->name + "\""});
  };
  for (const auto& x : b) {
    if (int rc = check_inside("--box", x); rc >= 0) return rc;
    ibr::add_box(sel, x);
  }
  for (const auto& x : e) {
    if (int rc = check_inside("--ellipse", {x[0] - x[2], x[1] - x[3], x[0] + x[2], x[1] + x[3]});
        rc >= 0)
      return rc;
    ibr::add_ellipse(sel, x);
  }
  for (const auto& x : p) {
    if (int rc = check_inside("--polygon", x); rc >= 0) return rc;
    ibr::add_polygon(sel, x);
  }
  if (!mask_path.empty()) {
    if (auto s = ibr::add_mask_file(sel, mask_path); !s) return ibr::tool::report(tool, s.error());
  }
  if (!sc.empty()) {  // the scissors follow the edges of the view as rendered
    for (const auto& x : sc) {
      if (int rc = check_inside("--scissors", x); rc >= 0) return rc;
    }
    ibr::RenderSettings rs;
    rs.mode = state.render.mode == "point" ? ibr::RenderMode::kPoint : ibr::RenderMode::kTriangle;
    rs.skin_threshold = state.render.skin_threshold;
    auto shown = ibr::render_scene(scenes, state, cam, rs, {});
    if (!shown) return ibr::tool::report(tool, shown.error());
    for (const auto& x : sc) ibr::add_scissors(sel, shown->result.color, x);
  }
  if (sel.count() == 0 && !allow_empty)
    return ibr::tool::report(tool, ibr::Error{"selection is empty"});

  auto hits = ibr::classify_view(scenes, state, **v, sel, tolerance);
  if (!hits) return ibr::tool::report(tool, hits.error());
  if (hits->count == 0 && !allow_empty) {
    return ibr::tool::report(tool, ibr::Error{"the selection hits no pixel of the active layer \"" +
                                              state.layers[state.active_layer].name + "\""});
  }
  ibr::apply_cut(state, *hits, {copy, more});
  if (!save_path.empty()) {
    if (auto s = ibr::save_selection(save_path, sel); !s) return ibr::tool::report(tool, s.error());
  }
  if (auto w = ibr::write_state(output, state); !w) return ibr::tool::report(tool, w.error());
  if (stats) {
    std::cerr << ibr::Json{{"selected_pixels", sel.count()},
                           {"pixels_tested", hits->pixels_tested},
                           {"hits", hits->count},
                           {"triangles_drawn", hits->render.triangles_drawn}}
                     .dump()
              << "\n";
  }
  return ibr::tool::kOk;
}
