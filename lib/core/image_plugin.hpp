// Internal to lib/core and its tests: reading through the ibr_oiio plugin (OpenImageIO,
// oiio_plugin_abi.h) whatever the file's format. image.cpp uses it for files that are neither
// PNG nor EXR; tests use it to compare the direct PNG/EXR readers with OpenImageIO and to
// write fixtures of other formats. The plugin is loaded on first use (dlopen) from, in order:
//   set_oiio_plugin_path()'s file only, when set (core/image.hpp; tools: $IBR_OIIO_PLUGIN),
//   else <dir of /proc/self/exe>/../lib/ibr/ibr_oiio.so (an installed layout), then the
//   build tree's ibr_oiio.so (compiled in by CMake).
// Once loading failed it is not retried; the error keeps dlerror's words.
#pragma once

#include <filesystem>
#include <string>

#include "core/image.hpp"
#include "core/result.hpp"

namespace ibr::detail {

// Loads the plugin if not yet loaded: its path, or the one-line reason it could not be
// loaded (dlerror for each place tried).
Result<std::string> load_oiio_plugin();

// As read_image_info / read_image_raw / read_color_image, but through OpenImageIO: the same
// code the library ran before it read PNG and EXR itself.
Result<ImageInfo> plugin_read_info(const std::filesystem::path& path);
Result<Image> plugin_read_raw(const std::filesystem::path& path, int channel = -1);
Result<Image> plugin_read_color(const std::filesystem::path& path);

// Writes float pixels in the format of the path's extension (OpenImageIO), bits 8, 16 or 32.
// Test fixtures only (not atomic, no sRGB encoding).
Status plugin_write(const std::filesystem::path& path, const Image& image, int bits);

}  // namespace ibr::detail
