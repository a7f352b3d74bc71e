// In-memory float images and image files: PNG (libpng) and OpenEXR (OpenEXR) read and
// written directly, any other format read through OpenImageIO, which is loaded (the ibr_oiio
// plugin, core/image_plugin.hpp; set_oiio_plugin_path names it) only when such a file is met.
// Reading picks the codec by the file's first bytes, writing by the extension. Layout and
// color conventions: core/conventions.hpp (top-down, row-major, interleaved; linear inside).
// Pixels are those OpenImageIO 2.4 gave (EXR channel order, PNG alpha association), so
// results do not depend on which path read a file. Reading different files from different
// threads at once is safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/big_buffer.hpp"
#include "core/result.hpp"

namespace ibr {

struct Image {
  int width = 0, height = 0, channels = 0;
  BigVector<float> pixels;  // width * height * channels values (core/big_buffer.hpp)

  Image() = default;
  Image(int w, int h, int c, float fill = 0.f)
      : width(w), height(h), channels(c), pixels(static_cast<std::size_t>(w) * h * c, fill) {}
  std::size_t index(int i, int j, int c = 0) const {
    return (static_cast<std::size_t>(j) * width + i) * channels + c;
  }
  float& at(int i, int j, int c = 0) { return pixels[index(i, j, c)]; }
  float at(int i, int j, int c = 0) const { return pixels[index(i, j, c)]; }
};

// What a file's header says, without reading pixels.
struct ImageInfo {
  int width = 0, height = 0, channels = 0;
  std::vector<std::string> channel_names;
  bool is_float = false;     // float/half data (linear) vs integer (sRGB for color)
  double integer_max = 1.0;  // 255 for 8-bit, 65535 for 16-bit; 1 for float
  std::string format;        // "png", "openexr", or OpenImageIO's format name ("jpeg", ...)
  // Every float- or double-typed header attribute, flattened to its values (for ibr:eyep etc.).
  std::map<std::string, std::vector<double>> numeric_attributes;
};

// Largest image accepted (width * height); bounds what a corrupt header may make us allocate.
constexpr std::int64_t kMaxImagePixels = std::int64_t(1) << 28;

// What an image file's header may ask for, decoded (width × height × channels × 4 bytes): by
// default 4096 MB. Checked on the header, before any pixel is allocated (for every format),
// so a hostile or corrupt header is a refusal, not an allocation; OpenImageIO's own
// "limits:imagesize_MB" is set to the same value when it reads a file. The render targets of a
// render are bounded alike (gl/framebuffer). Tools raise it with --max-image-mb. Process-wide,
// as OpenImageIO's own limit is (an attribute of the library, which this one sets): a safety
// bound every reader checks, not a setting of a render, so it is not carried by a
// RenderContext (render/render_context.hpp) but set once by the tool before it reads.
constexpr std::int64_t kDefaultMaxImageMB = 4096;
void set_max_image_mb(std::int64_t mb);
std::int64_t max_image_mb();

// Settings of the image libraries, which are process-wide by those libraries' design; a tool
// sets them from its flags and environment before its first image is read (tools/common).
// OpenEXR's (de)compression pool: n threads (0: on the calling thread only); by default the
// hardware's count (one: no pool). Takes effect only before the first EXR is read or written.
void set_exr_threads(int n);
// The one file the OpenImageIO plugin is loaded from (core/image_plugin.hpp); empty, the
// default: the installed place, then the build tree's. Before the first file of another
// format than PNG and EXR is read.
void set_oiio_plugin_path(const std::filesystem::path& path);

// The one check of every render's targets, on the GPU (gl/framebuffer) or the CPU (point
// mode), made before they are allocated: width x height pixels (supersampled) of RGBA32F
// color and a 32-bit depth, plus 16 bytes of ids per pixel `with_ids`, within max_image_mb().
// "a WxH render needs N MB of render targets, over the limit of L MB (...)".
Status check_render_targets(int width, int height, bool with_ids);
// Those targets' size in MB, rounded up.
std::int64_t render_target_mb(int width, int height, bool with_ids);

Result<ImageInfo> read_image_info(const std::filesystem::path& path);

// Reads channel `channel` (or all channels when channel < 0) as stored: float data as is,
// integer data as the integer values (0..255, 0..65535), not normalized. EXR channels are in
// OpenImageIO's order (R, G, B, Y, A, Z, ... first within a layer, layers by name; see
// exr_io.hpp); 2- and 4-channel PNGs have color associated with alpha as OpenImageIO does
// (c * a / max) — write_image divides it out again.
Result<Image> read_image_raw(const std::filesystem::path& path, int channel = -1);

// Reads an RGB color image in linear floats: integer formats sRGB-decoded, gray expanded to
// RGB, alpha dropped.
Result<Image> read_color_image(const std::filesystem::path& path);

struct WriteOptions {
  // Extra EXR header attributes written as doubles: 1 value -> double, 2 -> V2d, 3 -> V3d,
  // 9 -> M33d (rows), 16 -> M44d (rows); other counts -> floatvector (float precision).
  std::map<std::string, std::vector<double>> double_attributes;
  std::vector<std::string> channel_names;  // EXR; default Y (1 channel) / R,G,B,A,channel4...
  // PNG bits per channel: 8, or 16. At 16 bits a 1-channel image is data (a depth in
  // millimetres / 65535, say) stored linearly, round(clamp(v, 0, 1) * 65535); 2 to 4
  // channels are sRGB-encoded color (alpha linear) as at 8 bits.
  int png_bits = 8;
};

// Writes atomically (core/file_io.hpp). The format follows the extension: .png is 8-bit sRGB
// (values clamped to [0,1], then encoded; alpha, the last of 2 or 4 channels, linear, color
// divided by it; png_bits for 16), .exr is 32-bit float linear (zip compression), the same
// bytes for the same image (no time stamp).
Status write_image(const std::filesystem::path& path, const Image& image,
                   const WriteOptions& options = {});

float srgb_to_linear(float v);
float linear_to_srgb(float v);

}  // namespace ibr
