// Fuzz target paint: the paint color text of states (state/paint.hpp: a mask, ";", base64 of
// float32 colors). The first 2 bytes give the image size (width, height in 1..32), the rest is
// the text given to decode_paint. Checks: no crash, no undefined behaviour, no unbounded memory
// or time; a paint that decodes has width * height pixels, finite colors, and re-encodes
// (encode_paint) to the same text. And the other way, the rest read as painted pixels and their
// colors (float32 bits, non-finite ones replaced) encodes to text that decodes to that paint.
#include "state/paint.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const int width = 1 + data[0] % 32, height = 1 + data[1] % 32;
  const std::size_t n = std::size_t(width) * height;
  const std::string text = ibr::fuzz::text_of(data + 2, size - 2);
  if (auto p = ibr::decode_paint(text, width, height)) {
    FUZZ_CHECK(p->painted.size() == n && p->color.size() == n);
    for (std::size_t k = 0; k < n; ++k) {
      if (!p->painted[k]) continue;
      for (int c = 0; c < 3; ++c) FUZZ_CHECK(std::isfinite(p->color[k][c]));
    }
    FUZZ_CHECK(ibr::encode_paint(*p) == text);
  }
  if (text.size() >= 4) {
    ibr::Paint p = ibr::no_paint(width, height);
    for (std::size_t k = 0; k < n; ++k) {
      p.painted[k] = text[k % text.size()] & 1;
      if (!p.painted[k]) continue;
      for (int c = 0; c < 3; ++c) {
        float v;
        std::memcpy(&v, text.data() + (3 * k + c) % (text.size() - 3), sizeof v);
        p.color[k][c] = std::isfinite(v) ? v : 0.5f;
      }
    }
    auto back = ibr::decode_paint(ibr::encode_paint(p), width, height);
    FUZZ_CHECK(back && back->painted == p.painted);
    for (std::size_t k = 0; k < n; ++k) {
      if (p.painted[k]) FUZZ_CHECK(std::memcmp(&back->color[k], &p.color[k], 12) == 0);
    }
  }
  return 0;
}
