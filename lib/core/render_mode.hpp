// The renderer's primitive mode (thesis §4.6-4.7): held by the edit state (state/state.hpp)
// and the renderer's settings (render/render.hpp), so it lives below both. Its names are the
// state file's "render.mode" text and ibr-render's --mode values.
#pragma once

#include <optional>
#include <string_view>

namespace ibr {

enum class RenderMode { kPoint, kLine, kTriangle };

// "point", "line" or "triangle".
constexpr std::string_view render_mode_name(RenderMode mode) {
  switch (mode) {
    case RenderMode::kPoint:
      return "point";
    case RenderMode::kLine:
      return "line";
    case RenderMode::kTriangle:
      break;
  }
  return "triangle";
}

// The mode of a name render_mode_name gives; nothing for any other text.
constexpr std::optional<RenderMode> parse_render_mode(std::string_view name) {
  for (RenderMode m : {RenderMode::kPoint, RenderMode::kLine, RenderMode::kTriangle}) {
    if (render_mode_name(m) == name) return m;
  }
  return std::nullopt;
}

}  // namespace ibr
