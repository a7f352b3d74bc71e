// ibr-paste: a new layer from the clipboard, with the transforms it was cut with
// (thesis §5.7, docs/design.md §6.4).
#include "common/report_args.hpp"
#include "common/state_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/cut.hpp"
#include "state/workspace.hpp"

int main(int argc, char** argv) {
  const std::string tool = "ibr-paste";
  CLI::App app{"Paste the clipboard as a new layer (nothing moves until you move it).", tool};
  ibr::tool::add_version(app);
  std::string scene_path, state_path, output, name;
  ibr::tool::add_scene_state_options(app, scene_path, state_path);
  ibr::tool::add_output_state_option(app, output);
  app.add_option("--name", name, "name of the new layer (default layerN)");
  ibr::tool::Report report(tool);
  report.add_to(app);
  if (int rc = ibr::tool::parse(app, argc, argv); rc >= 0) return rc;
  if (auto w = ibr::check_writable_target(output); !w) return ibr::tool::report(tool, w.error());
  auto loaded = ibr::open_workspace(scene_path, state_path);
  if (!loaded) return ibr::tool::report(tool, loaded.error());
  report.stage("load");
  if (auto s = ibr::apply_paste(loaded->state, name); !s) return ibr::tool::report(tool, s.error());
  report.stage("paste");
  if (auto w = ibr::write_state(output, loaded->state); !w)
    return ibr::tool::report(tool, w.error());
  report.stage("write");
  report.counters["layers"] = loaded->state.layers.size();
  report.counters["sublayers_pasted"] = loaded->state.layers.back().sublayers.size();
  report.print_stats();
  return ibr::tool::kOk;
}
