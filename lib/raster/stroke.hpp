// Brush strokes on a pixel raster (thesis §6.2.1): Bresenham lines, brush discs and the
// footprint of a stroke, the primitives of the paint tools (raster/canvas.hpp).
//
// Units: display pixels, continuous coordinates in the frame of core/conventions.hpp (pixel
// (i, j) covers [i, i+1) x [j, j+1), its center is (i + 0.5, j + 0.5)). Every function clips
// to the raster; a segment with a non-finite coordinate draws nothing.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/result.hpp"

namespace ibr {

constexpr double kMaxBrush = 4096;                   // pixels of diameter
constexpr std::size_t kMaxStrokePoints = 1'000'000;  // points of one stroke, shape or polygon

// `v` as an ostream writes it by default (6 significant digits), for messages.
std::string number_text(double v);

// What is wrong with a brush diameter ("must be > 0, got -1"), empty when it is in
// (0, kMaxBrush].
std::string brush_problem(double brush);

// The brush and point-count limits, as the tools check their command-line strokes: an error
// when brush is not in (0, kMaxBrush] or `xy` (x, y, x, y, ...) holds more than
// kMaxStrokePoints points or a non-finite value.
Status check_stroke(const std::vector<double>& xy, double brush);

// The pixels of the 8-connected Bresenham line between two pixels, both included, in order
// from (x0, y0): max(|x1 - x0|, |y1 - y0|) + 1 of them. It depends only on the difference of
// the ends, so the lines between corresponding pixels of two equal discs are translates.
std::vector<std::pair<int, int>> bresenham_line(int x0, int y0, int x1, int y1);

// The footprint of a brush stroke, 1 byte per display pixel (1 = touched), for every tool that
// acts on the pixels a stroke touches. `xy` is a polyline x0, y0, x1, y1, ...; one point is one
// disc. The disc of diameter `brush` at a point covers the pixels whose centers lie within
// brush / 2 of its center, which is the point snapped to the nearest pixel center when
// round(brush) is odd and to the nearest pixel corner when it is even (so a disc is always the
// same set of pixels, brush wide and high, and a brush of 1 is one pixel). Consecutive discs
// are joined by the Bresenham lines between corresponding pixels of the two (their Minkowski
// sum with the line between the snapped centers): no gaps at any angle. Brushes below 1 paint
// as 1, above kMaxBrush as kMaxBrush (check_stroke refuses both first). Cost: per segment,
// O(brush * (brush + length)) plus the pixels it covers.
std::vector<std::uint8_t> stroke_footprint(int width, int height, const std::vector<double>& xy,
                                           double brush);

}  // namespace ibr
