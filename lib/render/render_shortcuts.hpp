// What render() does only to save work, each changing no pixel or only float rounding, as
// switches that turn it off: for the benchmarks that measure what it buys (bench/) and the
// tests that prove it changes nothing (tests/unit/test_render.cpp). No tool sets them, and
// render.hpp's render() always takes every shortcut.
#pragma once

#include <vector>

#include "render/render.hpp"

namespace ibr {

struct RenderShortcuts {
  // Line/triangle: leave out triangles that contain no pixel center (ViewCull) and points off
  // the display. Changes no pixel (tested).
  bool cull_empty = true;
  // Triangle mode: planar quads drawn as merged blocks (render/mesh.hpp). Changes colors by
  // float rounding only (tested). Line mode never merges (it shows the quads).
  bool merge_planar = true;
};

// render() with the shortcuts `x` allows.
Result<RenderResult> render(RenderContext& ctx, const std::vector<DrawItem>& items,
                            const Camera& display, const RenderSettings& settings,
                            const RenderShortcuts& x);

}  // namespace ibr
