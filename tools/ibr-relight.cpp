// ibr-relight: re-illuminate surfaces by painting light (thesis §6.3, docs/design.md §6.9): normals
// from the display's z-buffer, then c ± w · max(0, n·d)^e · l (or · c with a black light) on
// every reference pixel under each stroke, committed like paint. The operation is
// edit/relight_op.hpp's relight_view; this main parses and validates the command line.
#include <cmath>
#include <iostream>

#include "common/report_args.hpp"
#include "common/selection_args.hpp"
#include "common/shown_view.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/paint.hpp"
#include "edit/relight_op.hpp"
#include "render/normals.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-relight";
  CLI::App app{"Add or remove light by painting it on surfaces; it holds from every view.", tool};
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  ibr::tool::add_threads_option(app);
  std::string scene_path, state_path, output, view, light_text = "#ffffff", from_text, dir_text,
                                                    normals_path;
  std::vector<std::string> strokes;
  double brightness = 0.5, specular = 1, brush = ibr::kDefaultBrush,
         threshold = ibr::kDefaultNormalThreshold, tolerance = ibr::kDefaultTolerance;
  bool add = false, subtract = false;
  ibr::tool::SelectionArgs select;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  ibr::tool::add_output_state_option(app, output);
  std::string from_ref;
  auto* view_opt = ibr::tool::add_view_option(app, view, "lit in");
  ibr::tool::add_from_ref_option(app, from_ref, view_opt, "lit in");
  app.add_flag("--add", add, "add light");
  app.add_flag("--subtract", subtract, "remove light");
  app.add_option("--light-color", light_text,
                 "light color l: #rrggbb (sRGB) or r,g,b (linear); black = diffuse (the "
                 "pixel's own color); default #ffffff");
  app.add_option("--brightness", brightness, "brightness w >= 0 (default 0.5)");
  app.add_option("--specular", specular, "specular exponent e >= 0 (default 1)");
  app.add_option("--direction-from", from_text,
                 "d = the surface normal at display pixel x,y (the thesis' click)");
  app.add_option("--direction", dir_text, "d = the world direction dx,dy,dz");
  app.add_option("--stroke", strokes,
                 "paint light along \"x,y;x,y;...\" with the brush (repeatable; strokes compound)");
  app.add_option("--brush", brush, "stroke brush diameter in display pixels (default 15)");
  select.add_to(app);
  app.add_option("--normal-threshold", threshold,
                 "normals: skip neighbours farther than this times the depth (default 0.05)");
  ibr::tool::add_tolerance_option(app, tolerance);
  std::string references;
  ibr::tool::add_references_option(app, references);
  app.add_option("--save-normals", normals_path, "write the display normals as an EXR (x,y,z)");
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  const auto choice = ibr::tool::parse_references_option(references);
  if (!choice) return ibr::tool::usage_error(tool, choice.error().message);
  auto usage = [&](const std::string& m) { return ibr::tool::usage_error(tool, m); };
  if (add == subtract) return usage("give --add or --subtract");
  if (from_text.empty() == dir_text.empty())
    return usage("give --direction-from x,y or --direction dx,dy,dz");
  if (strokes.empty() == !select.given())
    return usage("give --stroke or a selection (--box, --ellipse, --polygon, --mask, --scissors)");
  if (std::string e = select.parse(); !e.empty()) return usage(e);
  ibr::RelightRequest request;
  request.direction_from_where = "--direction-from", request.stroke_where = "--stroke";
  for (const auto& t : strokes) {
    auto v = ibr::parse_points("--stroke", t, 1);
    if (!v) return usage(v.error().message);
    request.strokes.push_back(*v);
  }
  std::vector<double> dir;
  if (!from_text.empty()) {
    auto v = ibr::parse_numbers("--direction-from", from_text, 2);
    if (!v) return usage(v.error().message);
    request.direction_from = glm::dvec2((*v)[0], (*v)[1]);
  } else {
    auto v = ibr::parse_numbers("--direction", dir_text, 3);
    if (!v) return usage(v.error().message);
    dir = *v;
  }
  if (!normals_path.empty() && std::filesystem::path(normals_path).extension() != ".exr")
    return usage("--save-normals must end in .exr");
  // Values no run could accept are usage errors (exit 2; docs/cli.md).
  ibr::Light& light = request.light;
  auto lc = ibr::parse_color(light_text);
  if (!lc) return usage("--light-color: " + lc.error().message);
  light.color = *lc;
  if (!(std::isfinite(brightness) && brightness >= 0)) return usage("--brightness must be >= 0");
  if (!(std::isfinite(specular) && specular >= 0)) return usage("--specular must be >= 0");
  if (!(brush > 0 && brush <= ibr::kMaxBrush)) return usage("--brush must be in (0, 4096] pixels");
  if (!(std::isfinite(threshold) && threshold > 0)) return usage("--normal-threshold must be > 0");
  light.brightness = brightness, light.exponent = specular, light.subtract = subtract;
  request.brush = brush, request.tolerance = tolerance, request.normal_threshold = threshold;
  if (!dir.empty()) {
    const glm::dvec3 d(dir[0], dir[1], dir[2]);
    if (!(glm::length(d) > 0) || !std::isfinite(glm::length(d)))
      return usage("--direction must be a nonzero, finite vector");
    light.direction = glm::normalize(d);
  }
  for (const std::string& out : {output, normals_path}) {
    if (out.empty()) continue;
    if (auto w = ibr::check_writable_target(out); !w) return ibr::tool::report(tool, w.error());
  }

  auto opened = ibr::tool::open_and_render(scene_path, state_path, view, *choice, from_ref);
  if (!opened) return ibr::tool::report(tool, opened.error());
  ibr::tool::ShownView& o = **opened;
  report.record("load", o.ms_load);
  report.record("render", o.ms_render);
  if (select.given()) {
    auto s = select.build(*o.view, o.shown.color);
    if (!s) return ibr::tool::report(tool, s.error());
    request.selection = std::move(*s);
  }
  auto lit = ibr::relight_view(o.ctx.pool(), o.work.state, o.list, *o.view, o.shown, request);
  if (!lit) return ibr::tool::report(tool, lit.error());
  report.record("normals", lit->ms_normals);
  report.record("light", lit->ms_light);
  const ibr::Camera& cam = o.view->camera;
  if (!normals_path.empty()) {
    auto img = ibr::normals_image(lit->normals, cam.width, cam.height);
    if (auto w = ibr::write_image(normals_path, img); !w) return ibr::tool::report(tool, w.error());
  }
  if (auto w = ibr::write_state(output, o.work.state); !w)
    return ibr::tool::report(tool, w.error());
  report.stage("write");
  report.counters = {{"touched_pixels", lit->touched_pixels},
                     {"hits", lit->hits},
                     {"components_selected", o.list.data.size()},
                     {"triangles_drawn", o.shown.stats.triangles_drawn}};
  report.print_stats();
  return ibr::tool::kOk;
}
