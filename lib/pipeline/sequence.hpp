// Many displays from one load (docs/design.md §7.3): a camera path, an export's frames. Each
// display is drawn by the references `choice` picks for it (pipeline/select.hpp), as
// render_scene draws that display alone; they are all chosen first, on the candidates'
// proxies, and only the references some display picked are read, once (every drawn one when
// with_list is given); the context's GL context and caches serve every frame (its topologies
// not used by a block of frames are dropped after it). Frame k's sink runs on a writer thread
// while frame k + 1 renders (one frame in flight; sinks one at a time, in order), so what it
// writes never depends on how the displays were split between processes.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "pipeline/scene_render.hpp"

namespace ibr {

struct SequenceStats {
  std::uint64_t frames = 0;  // sunk
  std::uint64_t components_loaded = 0;
  std::uint64_t pixels_warped = 0;    // of the load
  std::uint64_t cache_loads = 0;      // the renders' RenderStats::cache_loads, summed
  double ms_load = 0, ms_render = 0;  // the sinks' own time is theirs to count
};

// The references a sequence holds at once, in bytes (estimated from their sizes: color,
// depth, disparity and mask per pixel): a path whose frames choose more is drawn in
// contiguous blocks of frames, each loading only the references its frames choose.
constexpr std::uint64_t kSequenceBudgetBytes = std::uint64_t(2) << 30;

struct SequenceOptions {
  RenderSettings settings;
  std::uint64_t budget_bytes = kSequenceBudgetBytes;
  std::vector<std::string> disabled;  // as render_scene's (pass them to open_workspace too)
  ReferenceChoice references;         // auto by default
  // Called on this thread before display k of n renders.
  std::function<void(std::size_t, std::size_t)> before;
};

// Renders displays[k] for every k in order, calling sink(k, result) for each (on the writer
// thread; it must not touch GL), then with_list(list) with the loaded references, if given.
// Stops at the first error of a render or a sink, after the sink in flight has finished.
Status render_sequence(RenderContext& ctx, std::span<const Scene> scenes, const State& state,
                       std::span<const Camera> displays, const SequenceOptions& options,
                       const std::function<Status(std::size_t, RenderResult&)>& sink,
                       SequenceStats& stats,
                       const std::function<Status(const DrawList&)>& with_list = {});

}  // namespace ibr
