// ibr-fill: fill what a removal revealed (edit/fill.hpp; docs/design.md §6.11): the surface
// behind the removed reference pixels, from what other references photographed there, then
// inpainted where none did, as a new layer that every view sees the same.
#include <iostream>

#include "common/context.hpp"
#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/fill.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-fill";
  CLI::App app{
      "Fill what a removal revealed: the surface behind the removed pixels, from other "
      "references first, inpainted where none saw it, as a new layer.",
      tool};
  ibr::tool::add_version(app);
  ibr::tool::add_gl_option(app);
  ibr::tool::add_threads_option(app);
  std::string scene_path, state_path, output;
  ibr::FillOptions o;
  bool no_inpaint = false;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  ibr::tool::add_output_state_option(app, output);
  app.add_flag("--clipboard", o.clipboard_only,
               "fill only the pixels the clipboard holds (the last cut), even where a moved copy "
               "of them is drawn (without it: every removed pixel that no layer draws)");
  app.add_flag("--no-inpaint", no_inpaint,
               "real pixels only: leave what no other reference saw unfilled");
  app.add_option("--patch", o.patch, "inpainting patch side in pixels, odd, 3-31 (default 7)");
  app.add_option("--name", o.layer_name,
                 "the fill layer's name (default \"fill\", \"fill-2\", ...)");
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  if (o.patch < 3 || o.patch > 31 || o.patch % 2 == 0)
    return ibr::tool::usage_error(tool, "--patch must be odd, from 3 to 31");
  o.inpaint = !no_inpaint;
  if (auto w = ibr::check_writable_target(output); !w) return ibr::tool::report(tool, w.error());
  auto loaded = ibr::open_workspace(scene_path, state_path);
  if (!loaded) return ibr::tool::report(tool, loaded.error());
  auto& [scenes, state] = *loaded;
  report.stage("load");
  ibr::RenderContext ctx(ibr::tool::context_options());
  auto filled = ibr::fill_removal(ctx, scenes, state, o);
  if (!filled) return ibr::tool::report(tool, filled.error());
  report.record("read", filled->ms_load);
  report.record("render", filled->ms_render);
  report.record("depth", filled->ms_depth);
  report.record("inpaint", filled->ms_inpaint);
  report.stage("fill");
  if (auto w = ibr::write_state(output, state); !w) return ibr::tool::report(tool, w.error());
  report.stage("write");
  report.counters["references"] = filled->references;
  report.counters["removed"] = filled->removed;
  report.counters["from_references"] = filled->from_references;
  report.counters["carried"] = filled->carried;
  report.counters["inpainted"] = filled->inpainted;
  report.counters["left"] = filled->left;
  report.info(std::to_string(filled->removed - filled->left) + " of " +
              std::to_string(filled->removed) + " removed pixels filled (" +
              std::to_string(filled->from_references) + " from other references, " +
              std::to_string(filled->carried) + " carried, " + std::to_string(filled->inpainted) +
              " inpainted) into layer \"" + state.layers.back().name + "\"");
  report.print_stats();
  return ibr::tool::kOk;
}
