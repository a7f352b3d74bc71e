// ibr-view path orbit|interpolate|references (edit/view_ops.hpp: camera paths, nerfstudio's
// camera_path.json): the subcommands, their checks, the path they make and its writing.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/context.hpp"
#include "common/report_args.hpp"
#include "common/tool.hpp"
#include "core/file_io.hpp"
#include "edit/view_ops.hpp"
#include "raster/selection.hpp"

namespace ibr::tool {

struct PathCommands {
  CLI::App* path = nullptr;
  CLI::App *orbit = nullptr, *interpolate = nullptr, *references = nullptr;
  int frames = 0;
  double degrees = 360, start = 0, elevation = 0, fps = 24;
  std::string pivot_text = "centroid", key_views, sweep_text, up_text;
  std::optional<glm::dvec3> pivot, up;      // check_usage: orbit's --pivot x,y,z, --up x,y,z
  std::optional<std::pair<double, double>> sweep;  // check_usage: --sweep A,B

  bool parsed() const { return path && path->parsed(); }

  void add_to(CLI::App& app) {
    path = app.add_subcommand("path", "write a camera path to -o (nerfstudio camera_path.json)");
    path->require_subcommand(1);
    path->fallthrough();
    path->add_option("--fps", fps, "frames per second of the path (default 24)")
        ->check(positive_finite());
    orbit = path->add_subcommand(
        "orbit", "turn the view (--view) about the scene's up through a pivot");
    orbit->add_option("--frames", frames, "number of frames (1..100000)")
        ->required()
        ->check(CLI::Range(1, 100000));
    orbit->add_option("--degrees", degrees,
                      "turn in degrees over the path, counterclockwise seen from above (default "
                      "360)");
    orbit->add_option("--start", start, "the first frame's turn from the view, degrees (default 0)");
    orbit->add_option("--sweep", sweep_text,
                      "A,B: turn from A to B degrees, both ends included (-30,30: centred on the "
                      "view); instead of --degrees and --start");
    orbit->add_option("--elevation", elevation,
                      "raise the eye first by this many degrees towards up, looking down at the "
                      "pivot (negative: lower it; default 0)");
    orbit->add_option("--up", up_text,
                      "x,y,z: the scene's up (default: the mean image-up of the references' "
                      "cameras)");
    orbit->add_option("--pivot", pivot_text,
                      "x,y,z | centroid: what the view shows, its mean point (default)");
    interpolate = path->add_subcommand(
        "interpolate", "a smooth path through display views (spline positions, slerp rotations)");
    interpolate->add_option("VIEWS", key_views, "VIEW,VIEW,...: names or indices (at least 2)")
        ->required();
    interpolate->add_option("--frames", frames, "number of frames (2..100000)")
        ->required()
        ->check(CLI::Range(2, 100000));
    references =
        path->add_subcommand("references", "the capture's own cameras, in the state's order");
  }

  // Returns -1 when all is well, else the exit status (the line printed).
  int check_usage(const std::string& tool) {
    if (!parsed() || !orbit->parsed()) return -1;
    if (pivot_text != "centroid") {
      auto v = parse_numbers("--pivot", pivot_text, 3);
      if (!v) return usage_error(tool, v.error().message + " or centroid");
      pivot = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
    }
    if (!up_text.empty()) {
      auto v = parse_numbers("--up", up_text, 3);
      if (!v) return usage_error(tool, v.error().message);
      up = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
      if (*up == glm::dvec3(0.0)) return usage_error(tool, "--up must be a nonzero vector");
    }
    if (!sweep_text.empty()) {
      if (orbit->count("--degrees") || orbit->count("--start"))
        return usage_error(tool, "--sweep goes without --degrees and --start");
      auto v = parse_numbers("--sweep", sweep_text, 2);
      if (!v) return usage_error(tool, v.error().message);
      if (frames < 2) return usage_error(tool, "--sweep needs --frames 2 or more");
      sweep = std::pair((*v)[0], (*v)[1]);
    }
    return -1;
  }

  // The path the parsed subcommand asks for, from display view `view` (orbit).
  Result<CameraPath> make(RenderContext& ctx, std::span<const Scene> scenes, const State& state,
                          const std::string& view) const {
    if (orbit->parsed()) {
      OrbitSpec spec;
      spec.frames = frames;
      spec.turn = sweep ? OrbitTurn{sweep->first, sweep->second, true}
                        : OrbitTurn{start, start + degrees, false};
      spec.elevation = elevation;
      spec.fps = fps;
      spec.pivot = pivot;
      spec.up = up;
      return orbit_of_view(ctx, scenes, state, view, spec);
    }
    if (interpolate->parsed()) {
      std::vector<std::string> names;
      std::istringstream in(key_views);
      for (std::string n; std::getline(in, n, ',');) names.push_back(n);
      return interpolate_views(state, names, frames, fps);
    }
    return references_path(scenes, state, fps);
  }

  // make(), then the path written to `output` (camera_path.json), with report's stages
  // ("path", "write") and its frames counted.
  Status write(RenderContext& ctx, std::span<const Scene> scenes, const State& state,
               const std::string& view, const std::string& output, Report& report) const {
    IBR_TRY(p, make(ctx, scenes, state, view));
    report.stage("path");
    IBR_CHECK(write_file_atomic(output, dump_json(camera_path_json(p))));
    report.stage("write");
    report.counters["frames"] = p.frames.size();
    return {};
  }
};

}  // namespace ibr::tool
