// Internal to lib/core (image.cpp and its codecs png_io, exr_io): the checks every image
// reader shares. Not a public header.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "core/image.hpp"
#include "core/result.hpp"

namespace ibr::detail {

// The header limit (image.hpp: kMaxImagePixels, max_image_mb()), checked on a header's
// width × height × channels before any pixel is allocated. Fails with
// "<path>: unreadable image: empty or invalid size" for a zero or negative size, and the
// size-limit messages otherwise.
Status check_decoded_size(const std::filesystem::path& path, std::int64_t width,
                          std::int64_t height, std::int64_t channels);

// Chooses the channels [begin, end) a reader decodes, once the header is known (`info`);
// fails to refuse the read ("has no channel 3").
using ChannelPick = std::function<Status(const ImageInfo& info, int& begin, int& end)>;

// A codec's message on one line (newlines become spaces; never empty).
std::string one_line(std::string s);

}  // namespace ibr::detail
