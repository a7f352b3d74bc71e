// PNG files read and written with libpng directly (internal to lib/core; image.hpp is the
// public API). Pixels as image.cpp wants them: interleaved, top-down, the stored integer
// values (0..255 or 0..65535) as floats.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "core/image.hpp"
#include "core/image_detail.hpp"
#include "core/result.hpp"

namespace ibr::detail {

// True when `bytes` (at least 8) start with the PNG signature.
bool is_png_signature(const unsigned char* bytes, std::size_t n);

// The header: size, channels after expansion (palette -> RGB, tRNS -> alpha, 1/2/4-bit gray
// -> 8-bit), names Y / Y,A / R,G,B / R,G,B,A, integer_max 255 or 65535, format "png".
// numeric_attributes stays empty (ibr reads none from PNGs).
Result<ImageInfo> read_png_info(const std::filesystem::path& path);

// The channels `pick` chooses, as stored integer values, except that color
// is multiplied by alpha (2- and 4-channel files) exactly as OpenImageIO 2.4 does, so that
// pixels read as before: c' = c * a / max (integer division) when the file has no gamma,
// else c' = trunc(c * (a / max)^gamma) with OpenImageIO's gamma (1 / gAMA, to 0.01).
// `info`, when given, receives the header. Errors name the path.
Result<Image> read_png(const std::filesystem::path& path, const ChannelPick& pick, ImageInfo* info);

// Encodes an image of 1 to 4 channels (Y, Y+A, RGB, RGBA) as a PNG in memory. bits 8 or 16.
// Values are clamped to [0,1]; color channels are sRGB-encoded, alpha (the last of 2 or 4)
// stays linear, and color is divided by alpha as OpenImageIO 2.4 does on write (c * max / a,
// integer, clamped; alpha 0 leaves c), the inverse of read_png's association. One-channel
// 16-bit images are data (a depth in millimetres, say): stored linearly, v * 65535, no sRGB.
// Errors carry no path (the caller adds "<path>: cannot write: ").
Result<std::string> encode_png(const Image& image, int bits);

// The same with the zlib level (0..9) and libpng filter set (PNG_FILTER_NONE ... PNG_ALL_FILTERS)
// given, for measuring them (bench); encode_png uses kPngZlibLevel and kPngFilters.
Result<std::string> encode_png(const Image& image, int bits, int zlib_level, int filters);

}  // namespace ibr::detail
