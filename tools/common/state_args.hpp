// The options of the tools that read a scene and an edit state, declared once so that their
// --help reads the same on every tool (docs/cli.md): -s/--scene, -i/--state, -o/--output (an
// output state), --view and --tolerance.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "common/tool.hpp"
#include "edit/classify.hpp"
#include "pipeline/select.hpp"

namespace ibr::tool {

// -s/--scene (required) and -i/--state (default: the initial state).
inline void add_scene_state_options(CLI::App& app, std::string& scene, std::string& state) {
  app.add_option("-s,--scene", scene, "scene manifest")->required();
  app.add_option("-i,--state", state, "input state ('-' = stdin); default: the initial state");
}

// -o/--output, the output state: required, or, with `not_for` (e.g. "list"), optional and
// said to be unused there.
inline CLI::Option* add_output_state_option(CLI::App& app, std::string& output,
                                            const std::string& not_for = "") {
  if (not_for.empty())
    return app.add_option("-o,--output", output, "output state ('-' = stdout)")->required();
  return app.add_option("-o,--output", output, "output state ('-' = stdout); not for " + not_for);
}

// --view: "display view <role> (name or index; default: the active one)"; `role` says what
// the tool does in it ("the selection is drawn in").
inline CLI::Option* add_view_option(CLI::App& app, std::string& view, const std::string& role) {
  return app.add_option("--view", view,
                        "display view " + role + " (name or index; default: the active one)");
}

// --from-ref: the view is reference NAME|INDEX's own (edit/view_ops.hpp: reference_view), so a
// selection is drawn on its pixels without a camera file; excludes --view.
inline CLI::Option* add_from_ref_option(CLI::App& app, std::string& from_ref, CLI::Option* view,
                                        const std::string& role) {
  return app
      .add_option(
          "--from-ref", from_ref,
          "reference NAME|INDEX whose own camera is the view " + role + " (not with --view)")
      ->excludes(view);
}

// --tolerance of a hit (edit/classify.hpp; default kDefaultTolerance), positive and finite.
inline CLI::Option* add_tolerance_option(CLI::App& app, double& tolerance) {
  return app
      .add_option("--tolerance", tolerance,
                  "relative depth tolerance of a hit, plus the local depth slope (default 0.01)")
      ->check(positive_finite());
}

// --references: which reference images draw the display (pipeline/select.hpp; default auto).
// Parsed by parse_references_option (a bad value is a usage error).
inline CLI::Option* add_references_option(CLI::App& app, std::string& text) {
  return app.add_option("--references", text,
                        "auto | all | N | NAME,...: the reference images that draw the view "
                        "(default auto)");
}

// The --references value, or the usage message for a bad one.
inline Result<ReferenceChoice> parse_references_option(const std::string& text) {
  return parse_references(text.empty() ? "auto" : text);
}

}  // namespace ibr::tool
