// Per-reference-pixel masks (docs/design.md §2, §5.2): one on/off byte per pixel in memory, run-length
// encoded in state files so that a state grows with the edits, not with the pixel count.
//
// Text form: "all" (every pixel on), "none" (every pixel off), or "rle:" + base64 (RFC 4648,
// no padding) of unsigned LEB128 varints: alternating run lengths, starting with an off run
// (possibly 0), in row-major pixel order, summing to exactly width * height. The encoding of a
// mask is unique (shortest form, runs after the first nonzero), so equal masks give equal bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace ibr {

using Mask = std::vector<std::uint8_t>;  // width * height bytes, nonzero = on

std::string encode_mask(const Mask& mask);

// Decodes `text` for a width x height image; refuses unknown forms, bad base64, truncated
// varints, zero-length runs after the first, runs that do not sum to width * height, and every
// other text that encode_mask does not write (varints longer than needed, "rle:" for a mask all
// on or all off), so a mask that decodes re-encodes to the same text.
Result<Mask> decode_mask(const std::string& text, int width, int height);

// RFC 4648 base64 without padding (masks and paint colors); decoding errors start with `what`.
std::string to_base64(const std::string& bytes);
Result<std::string> from_base64(const std::string& text, const std::string& what);

}  // namespace ibr
