// Fuzz target paint_ops: feeds the input as an ibr-paint --ops file's text to parse_json with
// its default limits and the document to parse_paint_ops, and applies the ops that parse
// (apply_paint_ops) to a 32x24 canvas, from color (1, 0, 0) and brush 3 as the command line's
// defaults would give. Checks: no crash, no undefined behaviour, no unbounded memory or time
// (a stroke is at most kMaxStrokePoints points, a brush at most kMaxBrush); every op parsed
// names where it came from, and the canvas keeps its size, 0/1 painted flags and finite colors
// (parse_color accepts only finite colors >= 0, the eyedropper picks the canvas's own).
#include <cmath>
#include <string>

#include "core/json_io.hpp"
#include "raster/paint_ops.hpp"
#include "fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto j = ibr::parse_json(ibr::fuzz::text_of(data, size), "ops.json");
  if (!j) return 0;
  auto ops = ibr::parse_paint_ops(*j, "ops.json");
  if (!ops) return 0;
  for (const ibr::PaintOp& op : *ops) FUZZ_CHECK(op.where.rfind("ops.json: [", 0) == 0);
  ibr::Image display(32, 24, 4, 1.f);
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 32; ++x) display.at(x, y, 0) = x < 16 ? 0.25f : 0.75f;
  }
  ibr::Canvas canvas = ibr::make_canvas(display);
  (void)ibr::apply_paint_ops(canvas, *ops, glm::vec3(1, 0, 0), 3);
  FUZZ_CHECK(canvas.color.size() == 32 * 24 && canvas.painted.size() == 32 * 24);
  for (std::size_t p = 0; p < canvas.color.size(); ++p) {
    FUZZ_CHECK(canvas.painted[p] <= 1);
    for (int c = 0; c < 3; ++c) FUZZ_CHECK(std::isfinite(canvas.color[p][c]));
  }
  return 0;
}
