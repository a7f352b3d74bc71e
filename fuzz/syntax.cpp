// Fuzz target syntax: the command-line shape and color syntax of ibr-cut, ibr-skin, ibr-paint
// and ibr-relight (--box, --ellipse, --polygon, --points, --color): the first byte gives a
// count (1..8), the rest is the text, given to parse_numbers (that many numbers), parse_points
// (at least that many points) and parse_color. Checks: no crash, no undefined behaviour, no
// unbounded memory or time; what parses is finite, parse_numbers gives exactly the count and
// parse_points pairs; numbers written back with 17 significant digits parse to the same values;
// an "r,g,b" color is >= 0 and a "#rrggbb" one in [0, 1].
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "raster/canvas.hpp"
#include "raster/selection.hpp"
#include "fuzz.hpp"

namespace {

std::string joined(const std::vector<double>& v, std::size_t from, std::size_t n) {
  std::string out;
  char buf[64];
  for (std::size_t k = from; k < from + n; ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", v[k]);
    if (k > from) out += ',';
    out += buf;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t count = 1 + data[0] % 8;
  const std::string text = ibr::fuzz::text_of(data + 1, size - 1);

  if (auto v = ibr::parse_numbers("--box", text, count)) {
    FUZZ_CHECK(v->size() == count);
    for (double d : *v) FUZZ_CHECK(std::isfinite(d));
    auto again = ibr::parse_numbers("--box", joined(*v, 0, v->size()), count);
    FUZZ_CHECK(again && *again == *v);
  }
  if (auto xy = ibr::parse_points("--polygon", text, count)) {
    FUZZ_CHECK(xy->size() % 2 == 0 && xy->size() / 2 >= count);
    for (double d : *xy) FUZZ_CHECK(std::isfinite(d));
    std::string points;
    for (std::size_t k = 0; k < xy->size(); k += 2) {
      if (k > 0) points += ';';
      points += joined(*xy, k, 2);
    }
    auto again = ibr::parse_points("--polygon", points, count);
    FUZZ_CHECK(again && *again == *xy);
  }
  if (auto c = ibr::parse_color(text)) {
    for (int k = 0; k < 3; ++k) {
      FUZZ_CHECK(std::isfinite((*c)[k]) && (*c)[k] >= 0);
      if (text.front() == '#') FUZZ_CHECK((*c)[k] <= 1);
    }
  }
  return 0;
}
