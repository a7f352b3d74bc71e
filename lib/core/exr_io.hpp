// OpenEXR files read and written with OpenEXR 3.1 directly (internal to lib/core; image.hpp
// is the public API). Every channel (half, float or uint) is read as float.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/image_detail.hpp"
#include "core/result.hpp"

namespace ibr::detail {

// True when `bytes` (at least 4) start with the OpenEXR magic number 76 2f 31 01.
bool is_exr_magic(const unsigned char* bytes, std::size_t n);

// The header of the first part: the data window's size, the channels in OpenImageIO 2.4's
// order (exr_channel_order), is_float true, integer_max 1, format "openexr", and every
// float- or double-typed attribute flattened (float, double, v2/v3 f/d, m33/m44 f/d (rows),
// box2f, floatvector, chromaticities), under OpenImageIO's names for the standard ones
// (pixelAspectRatio -> PixelAspectRatio, ...), ibr:eyep and ibr:P as they are.
Result<ImageInfo> read_exr_info(const std::filesystem::path& path);

// The channels `pick` chooses (of that order; only those are decoded), the data window, as
// float. `info`, when given, receives the header. Errors name the path.
Result<Image> read_exr(const std::filesystem::path& path, const ChannelPick& pick, ImageInfo* info);

// OpenImageIO 2.4's channel order for these EXR channel names: grouped by layer (the part up
// to the last '.', none first), then within a layer R, G, B, Y, A, Z... before the others,
// with X, Y, Z together in a layer that has X and Y or Z. Exposed for the tests.
std::vector<std::string> exr_channel_order(const std::vector<std::string>& names);

// Encodes a 32-bit float, ZIP-compressed, scanline EXR in memory. Channel names: `names`
// where given, else Y (1 channel) or R, G, B, A, channel4, ... (OpenImageIO's defaults).
// Attributes: 1 value -> double, 2 -> v2d, 3 -> v3d, 9 -> m33d (rows), 16 -> m44d (rows),
// other counts -> floatvector (float precision; OpenEXR has no double vector). No time stamp:
// the same image gives the same bytes. Errors carry no path.
Result<std::string> encode_exr(const Image& image, const std::vector<std::string>& names,
                               const std::map<std::string, std::vector<double>>& attributes);

// Threads OpenEXR (de)compresses with: a process-wide pool, made once on first use with
// set_exr_threads()'s count (core/image.hpp).
int exr_threads();

}  // namespace ibr::detail
