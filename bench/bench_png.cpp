// bench-png: what writing a frame as PNG costs in memory, before the file (lib/core/png_io.hpp):
// the median over REPEATS encodings of IMAGE (an EXR, as read: a frame ibr-render wrote as .exr,
// say) as an 8-bit sRGB PNG, as write_image encodes it, and with zlib level 0 (no compression: the
// quantization and libpng's rows alone). Prints one JSON object.
// usage: bench-png IMAGE [REPEATS]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench_stats.hpp"
#include "core/image.hpp"
#include "core/png_io.hpp"
#include "core/timer.hpp"

namespace {

using ibr::Clock;
using ibr::ms_since;

using ibr::bench::median;

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench-png IMAGE [REPEATS]\n");
    return 2;
  }
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 15;
  auto image = ibr::read_image_raw(argv[1]);
  if (!image) {
    std::fprintf(stderr, "bench-png: error: %s\n", image.error().message.c_str());
    return 1;
  }
  std::vector<double> ms, ms0;
  std::size_t bytes = 0, bytes0 = 0;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    auto png = ibr::detail::encode_png(*image, 8);
    ms.push_back(ms_since(t0));
    t0 = Clock::now();
    auto raw = ibr::detail::encode_png(*image, 8, 0, 0x08 /* PNG_FILTER_NONE */);
    ms0.push_back(ms_since(t0));
    if (!png || !raw) {
      std::fprintf(stderr, "bench-png: error: cannot encode %s\n", argv[1]);
      return 1;
    }
    bytes = png->size(), bytes0 = raw->size();
  }
  std::printf(
      "{\"width\":%d,\"height\":%d,\"channels\":%d,\"ms\":%.3f,\"bytes\":%zu,"
      "\"ms_level0\":%.3f,\"bytes_level0\":%zu}\n",
      image->width, image->height, image->channels, median(ms), bytes, median(ms0), bytes0);
}
