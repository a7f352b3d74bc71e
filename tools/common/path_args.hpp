// ibr-render --path (pipeline/path_render.hpp): its options, their checks, and the run.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/context.hpp"
#include "common/progress.hpp"
#include "common/report_args.hpp"
#include "common/tool.hpp"
#include "pipeline/path_render.hpp"

namespace ibr::tool {

struct PathArgs {
  std::string file, frames, shard, progress = "auto";
  bool skip_existing = false;
  FramePattern pattern;  // check_usage: -o parsed
  CameraPath path;       // load
  FrameRange range;      // load

  bool on() const { return !file.empty(); }

  void add_to(CLI::App& app) {
    app.add_option("--path", file,
                   "render every frame of a camera path (nerfstudio camera_path.json) in one "
                   "process; -o then holds a frame number (%05d)");
    app.add_option("--frames", frames, "with --path: frames A-B only (0-based, inclusive)");
    app.add_option("--shard", shard,
                   "with --path: shard I/N of the frames (1-based, contiguous blocks)");
    app.add_flag("--skip-existing", skip_existing, "with --path: leave frames already written");
    add_progress_option(app, progress);
  }

  // The usage checks: what goes with --path only, or not with it; -o, --frames and --shard.
  // Returns -1 when all is well, else the exit status (the line printed).
  int check_usage(const std::string& tool, const CLI::App& app, const std::string& output) {
    for (const char* o : {"--frames", "--shard", "--skip-existing", "--progress"}) {
      if (!on() && app.count(o)) return usage_error(tool, std::string(o) + " goes with --path");
    }
    if (!on()) return -1;
    for (const char* o : {"--view", "--camera", "--from-ref", "--magnify"}) {
      if (app.count(o)) return usage_error(tool, std::string(o) + ": --path renders its own cameras");
    }
    auto p = parse_frame_pattern(output);
    if (!p) return usage_error(tool, p.error().message);
    pattern = *p;
    if (!frames.empty()) {
      auto f = parse_frames_option(frames);
      if (!f) return usage_error(tool, f.error().message);
      chosen_ = *f;
    }
    if (!shard.empty()) {
      auto sh = parse_shard_option(shard);
      if (!sh) return usage_error(tool, sh.error().message);
      shard_ = *sh;
    }
    return -1;
  }

  // Reads the path and chooses its frames (before any scene file is read): -1 or the exit
  // status.
  int load(const std::string& tool, const std::string& output) {
    auto p = read_camera_path(file);
    if (!p) return report(tool, p.error());
    path = std::move(*p);
    auto r = choose_frames(path.frames.size(), chosen_, shard_.first, shard_.second);
    if (!r) return report(tool, r.error());
    range = *r;
    if (range.end - range.begin > 1 && !pattern.numbered)
      return usage_error(
          tool, "-o " + output + ": more than one frame needs a frame number in the name (%05d)");
    return -1;
  }

  // Renders the chosen frames with `options` (its output, range and callbacks set here); with
  // `stats`, one JSON line of counters and milliseconds. Returns the exit status.
  int run(const std::string& tool, const Report& rep, RenderContext& ctx,
          std::span<const Scene> scenes, const State& state, PathRenderOptions options,
          bool stats) {
    options.output = pattern;
    options.range = range;
    options.skip_existing = skip_existing;
    Progress bar(rep, 4, progress == "json");
    options.starting = [&](std::size_t i, std::size_t n, std::size_t k) {
      bar.frame(i, n, frame_file(pattern, k));
    };
    const std::size_t n = range.end - range.begin;
    options.written = [&](std::size_t k, const std::string& f, double ms) {
      bar.written(k, n, ms, f);
    };
    auto r = render_path(ctx, scenes, state, path, options);
    if (!r) {
      bar.abandon();
      return report(tool, r.error());
    }
    bar.finish();
    if (stats) {
      const Json j{{"frames", r->sequence.frames},
                   {"skipped", r->skipped},
                   {"components_loaded", r->sequence.components_loaded},
                   {"pixels_warped", r->sequence.pixels_warped},
                   {"cache_loads", r->sequence.cache_loads},
                   {"ms",
                    {{"load", r->sequence.ms_load},
                     {"render", r->sequence.ms_render},
                     {"write", r->ms_write}}}};
      std::cerr << j.dump() << "\n";
    }
    return kOk;
  }

 private:
  std::optional<std::pair<std::size_t, std::size_t>> chosen_;
  std::pair<int, int> shard_{1, 1};
};

}  // namespace ibr::tool
