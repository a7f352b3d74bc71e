// ibr-relight: re-illuminate surfaces by painting light (thesis §6.3, DESIGN §6.9): normals
// from the display's z-buffer, then c ± w · max(0, n·d)^e · l (or · c with a black light) on
// every reference pixel under each stroke, committed like paint.
#include <chrono>
#include <cmath>
#include <iostream>

#include "common/selection_args.hpp"
#include "common/shown_view.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/paint.hpp"
#include "raster/canvas.hpp"
#include "render/normals.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-relight";
  CLI::App app{"Add or remove light by painting it on surfaces; it holds from every view.", tool};
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  std::string scene_path, state_path, output, view, light_text = "#ffffff", from_text, dir_text,
                                                    normals_path;
  std::vector<std::string> strokes;
  double brightness = 0.5, specular = 1, brush = 15, threshold = ibr::kDefaultNormalThreshold,
         tolerance = ibr::kDefaultTolerance;
  bool add = false, subtract = false, stats = false;
  ibr::tool::SelectionArgs select;
  app.add_option("-s,--scene", scene_path, "scene manifest")->required();
  app.add_option("-i,--state", state_path, "input state ('-' = stdin); default: the initial state");
  app.add_option("-o,--output", output, "output state ('-' = stdout)")->required();
  app.add_option("--view", view, "display view lit in (default: the active one)");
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
  app.add_option("--tolerance", tolerance,
                 "relative depth tolerance of a hit, plus the local depth slope (default 0.01)")
      ->check(ibr::tool::positive_finite());
  app.add_option("--save-normals", normals_path, "write the display normals as an EXR (x,y,z)");
  app.add_flag("--stats", stats, "print counters and milliseconds as one JSON object on stderr");
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  auto usage = [&](const std::string& m) { return ibr::tool::usage_error(tool, m); };
  auto error = [&](const std::string& m) { return ibr::tool::report(tool, ibr::Error{m}); };
  if (add == subtract) return usage("give --add or --subtract");
  if (from_text.empty() == dir_text.empty())
    return usage("give --direction-from x,y or --direction dx,dy,dz");
  if (strokes.empty() == !select.given())
    return usage("give --stroke or a selection (--box, --ellipse, --polygon, --mask, --scissors)");
  if (std::string e = select.parse(); !e.empty()) return usage(e);
  std::vector<std::vector<double>> lines;
  for (const auto& t : strokes) {
    auto v = ibr::parse_points("--stroke", t, 1);
    if (!v) return usage(v.error().message);
    lines.push_back(*v);
  }
  std::vector<double> from, dir;
  if (!from_text.empty()) {
    auto v = ibr::parse_numbers("--direction-from", from_text, 2);
    if (!v) return usage(v.error().message);
    from = *v;
  } else {
    auto v = ibr::parse_numbers("--direction", dir_text, 3);
    if (!v) return usage(v.error().message);
    dir = *v;
  }
  if (!normals_path.empty() && std::filesystem::path(normals_path).extension() != ".exr")
    return usage("--save-normals must end in .exr");
  // Bad values are data errors (exit 1).
  ibr::Light light;
  auto lc = ibr::parse_color(light_text);
  if (!lc) return error("--light-color: " + lc.error().message);
  light.color = *lc;
  if (!(std::isfinite(brightness) && brightness >= 0)) return error("--brightness must be >= 0");
  if (!(std::isfinite(specular) && specular >= 0)) return error("--specular must be >= 0");
  if (!(brush > 0 && brush <= ibr::kMaxBrush)) return error("--brush must be in (0, 4096] pixels");
  if (!(std::isfinite(threshold) && threshold > 0)) return error("--normal-threshold must be > 0");
  light.brightness = brightness, light.exponent = specular, light.subtract = subtract;
  if (!dir.empty()) {
    const glm::dvec3 d(dir[0], dir[1], dir[2]);
    if (!(glm::length(d) > 0) || !std::isfinite(glm::length(d)))
      return error("--direction must be a nonzero, finite vector");
    light.direction = glm::normalize(d);
  }
  for (const std::string& out : {output, normals_path}) {
    if (out.empty()) continue;
    if (auto w = ibr::check_writable_target(out); !w) return ibr::tool::report(tool, w.error());
  }

  auto opened = ibr::tool::open_and_render(scene_path, state_path, view);
  if (!opened) return ibr::tool::report(tool, opened.error());
  ibr::tool::ShownView& o = **opened;
  ibr::State& state = o.work.state;
  const ibr::Camera& cam = o.view->camera;
  auto t1 = std::chrono::steady_clock::now();
  const ibr::NormalMap normals = ibr::normals_from_z(o.shown.z, cam, threshold);
  const double ms_normals = ibr::tool::ms_since(t1);
  if (!from.empty()) {
    if (!(from[0] >= 0 && from[0] < cam.width && from[1] >= 0 && from[1] < cam.height))
      return error("--direction-from " + from_text + " is outside the display view");
    const glm::vec3 n = normals.n[std::size_t(from[1]) * cam.width + std::size_t(from[0])];
    if (n == glm::vec3(0.f))
      return error("--direction-from " + from_text + " is a hole: no surface there");
    light.direction = glm::normalize(glm::dvec3(n));
  }
  if (!normals_path.empty()) {
    ibr::Image img(cam.width, cam.height, 3);
    for (std::size_t p = 0; p < normals.n.size(); ++p) {
      for (int c = 0; c < 3; ++c) img.pixels[3 * p + c] = normals.n[p][c];
    }
    if (auto w = ibr::write_image(normals_path, img); !w) return ibr::tool::report(tool, w.error());
  }
  // Each stroke (or the selection) lights the pixels it touches once; strokes compound.
  t1 = std::chrono::steady_clock::now();
  std::vector<ibr::Selection> regions;
  if (select.given()) {
    auto s = select.build(*o.view, o.shown.color);
    if (!s) return ibr::tool::report(tool, s.error());
    regions.push_back(std::move(*s));
  }
  for (const auto& xy : lines) {
    if (auto s = ibr::check_stroke(xy, brush); !s) return error("--stroke: " + s.error().message);
    if (ibr::outside({cam.width, cam.height, {}}, xy)) {
      return error("--stroke lies outside the " + std::to_string(cam.width) + "x" +
                   std::to_string(cam.height) + " display view \"" + o.view->name + "\"");
    }
    regions.push_back(
        {cam.width, cam.height, ibr::stroke_footprint(cam.width, cam.height, xy, brush)});
  }
  std::uint64_t touched = 0, hit = 0;
  for (const ibr::Selection& r : regions) {
    auto hits = ibr::classify_against(state, o.list, *o.view, r, tolerance, o.shown.z, true);
    if (!hits) return ibr::tool::report(tool, hits.error());
    ibr::apply_light(state, *hits, o.list, normals.n, light);
    touched += r.count(), hit += hits->count;
  }
  const double ms_light = ibr::tool::ms_since(t1);
  t1 = std::chrono::steady_clock::now();
  if (auto w = ibr::write_state(output, state); !w) return ibr::tool::report(tool, w.error());
  if (stats) {
    std::cerr << ibr::Json{{"touched_pixels", touched},
                           {"hits", hit},
                           {"triangles_drawn", o.shown.stats.triangles_drawn},
                           {"ms",
                            {{"load", o.ms_load},
                             {"render", o.ms_render},
                             {"normals", ms_normals},
                             {"light", ms_light},
                             {"write", ibr::tool::ms_since(t1)}}}}
                     .dump()
              << "\n";
  }
  return ibr::tool::kOk;
}
