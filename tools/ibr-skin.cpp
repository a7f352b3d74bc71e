// ibr-skin: skin removal (thesis §4.7, §5.6): set the Threshold lever, or cut along a
// one-pixel-wide polyline with the scalpel (the cut pixels are discarded, not kept).
#include <iostream>

#include "common/context.hpp"
#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/view_ops.hpp"
#include "raster/selection.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-skin";
  CLI::App app{"Set the skin threshold, or cut skins with the scalpel.", tool};
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  ibr::tool::add_threads_option(app);
  std::string scene_path, state_path, output, view, scalpel;
  double threshold = 0, tolerance = ibr::kDefaultTolerance;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  ibr::tool::add_output_state_option(app, output);
  std::string from_ref;
  auto* view_opt = ibr::tool::add_view_option(app, view, "the scalpel is drawn in");
  ibr::tool::add_from_ref_option(app, from_ref, view_opt, "the scalpel is drawn in");
  auto* t = app.add_option("--threshold", threshold,
                           "the Threshold lever in (0, 1]: drop quads whose edges run this close "
                           "to the reference ray (cosine); 1 keeps every quad");
  auto* k = app.add_option("--scalpel", scalpel,
                           "cut along the polyline \"x,y;x,y;...\" (display pixels)");
  ibr::tool::add_tolerance_option(app, tolerance);
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  if (!t->count() && !k->count())
    return ibr::tool::usage_error(tool, "give --threshold or --scalpel");
  if (t->count() && !(threshold > 0 && threshold <= 1)) {
    return ibr::tool::usage_error(tool, "--threshold must be in (0, 1]");
  }
  std::vector<double> line;
  if (k->count()) {
    auto v = ibr::parse_points("--scalpel", scalpel, 2);
    if (!v) return ibr::tool::usage_error(tool, v.error().message);
    line = *v;
  }
  if (auto w = ibr::check_writable_target(output); !w) return ibr::tool::report(tool, w.error());
  auto loaded = ibr::open_workspace(scene_path, state_path);
  if (!loaded) return ibr::tool::report(tool, loaded.error());
  auto& [scenes, state] = *loaded;
  report.stage("load");
  std::uint64_t cut = 0;
  if (t->count()) state.render.skin_threshold = threshold;
  if (!line.empty()) {
    auto v = ibr::view_or_reference(scenes, state, view, from_ref);
    if (!v) return ibr::tool::report(tool, v.error());
    const ibr::Camera& cam = v->camera;
    ibr::Selection sel{cam.width, cam.height,
                       std::vector<std::uint8_t>(std::size_t(cam.width) * cam.height, 0)};
    if (ibr::outside(sel, line)) {
      return ibr::tool::report(
          tool, ibr::outside_view_error("--scalpel", cam.width, cam.height, v->name));
    }
    ibr::add_polyline(sel, line);
    ibr::RenderContext ctx(ibr::tool::context_options());
    auto hits = ibr::classify_view(ctx, scenes, state, *v, sel, tolerance);
    if (!hits) return ibr::tool::report(tool, hits.error());
    ibr::CutOptions o;
    o.discard = true;
    ibr::apply_cut(state, *hits, o);
    cut = hits->count;
    report.stage("scalpel");
  }
  if (auto w = ibr::write_state(output, state); !w) return ibr::tool::report(tool, w.error());
  report.stage("write");
  report.counters["scalpel_hits"] = cut;
  report.counters["skin_threshold"] = state.render.skin_threshold;
  report.print_stats();
  return ibr::tool::kOk;
}
