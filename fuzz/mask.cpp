// Fuzz target mask: the run-length mask text of states (state/mask.hpp). The first 2 bytes give
// the image size (width, height in 1..64), the rest is the text given to decode_mask. Checks:
// no crash, no undefined behaviour, no unbounded memory or time; a mask that decodes has
// width * height bytes and re-encodes (encode_mask) to the same text, so equal masks are equal
// bytes in a state. And the other way, the rest read as a mask (one byte a pixel, cycled to the
// size) encodes to text that decodes to that mask.
#include "state/mask.hpp"

#include <string>

#include "fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const int width = 1 + data[0] % 64, height = 1 + data[1] % 64;
  const std::string text = ibr::fuzz::text_of(data + 2, size - 2);
  if (auto m = ibr::decode_mask(text, width, height)) {
    FUZZ_CHECK(m->size() == std::size_t(width) * height);
    FUZZ_CHECK(ibr::encode_mask(*m) == text);
  }
  if (!text.empty()) {
    ibr::Mask mask(std::size_t(width) * height);
    for (std::size_t p = 0; p < mask.size(); ++p) mask[p] = text[p % text.size()] & 1;
    auto back = ibr::decode_mask(ibr::encode_mask(mask), width, height);
    FUZZ_CHECK(back && *back == mask);
  }
  return 0;
}
