// Grids of thumbnails (ibr-info --sheet: the contact sheet and the mask sheet): a sheet of
// cols x rows cells of thumb x thumb pixels with 4-pixel gaps on a dark gray ground, and the
// box filter that shrinks a source image into one cell. Linear RGB.
#pragma once

#include <algorithm>

#include "core/image.hpp"

namespace ibr {

constexpr int kThumbnailGap = 4;           // pixels between cells and around the grid
constexpr float kThumbnailGround = 0.05f;  // the sheet's color where no thumbnail is

// An empty 3-channel sheet for cols x rows cells.
inline Image thumbnail_sheet(int cols, int rows, int thumb) {
  const int cell = thumb + kThumbnailGap;
  return Image(cols * cell + kThumbnailGap, rows * cell + kThumbnailGap, 3, kThumbnailGround);
}

// Draws a width x height source into cell (col, row) of `sheet`, scaled by 1/s with
// s = max(1, max(width, height) / thumb) and centered in the cell: each thumbnail pixel is the
// mean over the source pixels whose centers fall in it of value(i, j, channel) (a double;
// 0 leaves a pixel out of the sum but not of the mean).
template <class Value>
void draw_thumbnail(Image& sheet, int thumb, int col, int row, int width, int height, Value value) {
  const int cell = thumb + kThumbnailGap;
  const double s = std::max(1.0, std::max(width, height) / double(thumb));
  const int tw = std::max(1, int(width / s)), th = std::max(1, int(height / s));
  const int ox = kThumbnailGap + col * cell + (thumb - tw) / 2,
            oy = kThumbnailGap + row * cell + (thumb - th) / 2;
  for (int y = 0; y < th; ++y) {
    const int y0 = int(y * s), y1 = std::max(y0 + 1, std::min(height, int((y + 1) * s)));
    for (int x = 0; x < tw; ++x) {
      const int x0 = int(x * s), x1 = std::max(x0 + 1, std::min(width, int((x + 1) * s)));
      const double n = double(x1 - x0) * (y1 - y0);
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int j = y0; j < y1; ++j) {
          for (int i = x0; i < x1; ++i) sum += value(i, j, c);
        }
        sheet.at(ox + x, oy + y, c) = float(sum / n);
      }
    }
  }
}

}  // namespace ibr
