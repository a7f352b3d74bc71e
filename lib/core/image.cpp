// Image files (image.hpp): PNG and OpenEXR read and written directly (png_io, exr_io); any
// other format read through OpenImageIO in the ibr_oiio plugin (image_plugin.hpp), loaded
// with dlopen only when such a file is met, so a process that reads PNG and EXR only never
// loads OpenImageIO. Reading picks the codec by the file's first bytes (the PNG signature,
// the EXR magic 76 2f 31 01), not by its name; writing by the extension (.png, .exr).
// Contract: no exception leaves; nothing is printed (stderr is pointed at /dev/null while an
// OpenImageIO codec runs, reference-counted so that concurrent reads restore it once);
// errors are one line naming the file. Reading different files from different threads at
// once is safe.
#include "core/image.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "core/exr_io.hpp"
#include "core/file_io.hpp"
#include "core/image_detail.hpp"
#include "core/image_plugin.hpp"
#include "core/oiio_plugin_abi.h"
#include "core/png_io.hpp"

namespace ibr {

namespace detail {

std::string one_line(std::string s) {
  for (char& ch : s) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "unknown error" : s;
}

}  // namespace detail

namespace {

using detail::one_line;

std::atomic<std::int64_t> g_max_image_mb{kDefaultMaxImageMB};

std::string lower_ext(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

// Some codecs OpenImageIO runs print their own line on stderr before OpenImageIO reports the
// error; ibr's errors are one line, so stderr points at /dev/null while such a codec runs.
// Process-wide and reference-counted: the first of overlapping readers saves and redirects
// fd 2, the last restores it.
class QuietStderr {
 public:
  QuietStderr() {
    std::lock_guard lock(mutex());
    if (count()++ > 0) return;
    std::fflush(stderr);
    saved() = ::dup(2);
    int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved() >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::lock_guard lock(mutex());
    if (--count() > 0) return;
    if (saved() >= 0) {
      ::dup2(saved(), 2);
      ::close(saved());
      saved() = -1;
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& count() {
    static int n = 0;
    return n;
  }
  static int& saved() {
    static int fd = -1;
    return fd;
  }
};

// ---- The OpenImageIO plugin -------------------------------------------------------------

std::filesystem::path& plugin_path() {  // set_oiio_plugin_path()'s
  static std::filesystem::path path;
  return path;
}

struct Plugin {
  void* handle = nullptr;
  std::string path;
  ibr_oiio_open_fn open = nullptr;
  ibr_oiio_close_fn close = nullptr;
  ibr_oiio_header_fn header = nullptr;
  ibr_oiio_format_fn format = nullptr;
  ibr_oiio_channel_name_fn channel_name = nullptr;
  ibr_oiio_attribute_fn attribute = nullptr;
  ibr_oiio_read_fn read = nullptr;
  ibr_oiio_last_error_fn last_error = nullptr;
  ibr_oiio_write_fn write = nullptr;
};

// Loaded once per process (never unloaded); a failure is remembered.
Result<const Plugin*> plugin() {
  static std::mutex mutex;
  static bool tried = false;
  static Plugin loaded;
  static std::string error;
  std::lock_guard lock(mutex);
  if (tried) {
    if (loaded.handle) return &loaded;
    return fail(error);
  }
  tried = true;
  std::vector<std::string> candidates;
  if (const std::filesystem::path& only = plugin_path(); !only.empty()) {
    candidates.push_back(only.string());  // when set, the only place tried
  } else {
    std::error_code ec;
    auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      auto installed = exe.parent_path().parent_path() / "lib" / "ibr" / "ibr_oiio.so";
      if (std::filesystem::exists(installed, ec)) candidates.push_back(installed.string());
    }
#ifdef IBR_OIIO_PLUGIN_BUILD_PATH
    candidates.push_back(IBR_OIIO_PLUGIN_BUILD_PATH);
#endif
  }
  if (candidates.empty()) {
    error = "no ibr_oiio.so installed beside the program and no IBR_OIIO_PLUGIN";
    return fail(error);
  }
  std::string why;
  for (const auto& path : candidates) {
    dlerror();
    void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* e = dlerror();
      why = e ? e : (path + ": cannot be loaded");
      continue;
    }
    auto sym = [&](const char* name) { return ::dlsym(h, name); };
    auto version = reinterpret_cast<ibr_oiio_abi_version_fn>(sym("ibr_oiio_abi_version"));
    Plugin p;
    p.handle = h;
    p.path = path;
    p.open = reinterpret_cast<ibr_oiio_open_fn>(sym("ibr_oiio_open"));
    p.close = reinterpret_cast<ibr_oiio_close_fn>(sym("ibr_oiio_close"));
    p.header = reinterpret_cast<ibr_oiio_header_fn>(sym("ibr_oiio_header"));
    p.format = reinterpret_cast<ibr_oiio_format_fn>(sym("ibr_oiio_format"));
    p.channel_name = reinterpret_cast<ibr_oiio_channel_name_fn>(sym("ibr_oiio_channel_name"));
    p.attribute = reinterpret_cast<ibr_oiio_attribute_fn>(sym("ibr_oiio_attribute"));
    p.read = reinterpret_cast<ibr_oiio_read_fn>(sym("ibr_oiio_read"));
    p.last_error = reinterpret_cast<ibr_oiio_last_error_fn>(sym("ibr_oiio_last_error"));
    p.write = reinterpret_cast<ibr_oiio_write_fn>(sym("ibr_oiio_write"));
    if (!version || version() != IBR_OIIO_ABI_VERSION || !p.open || !p.close || !p.header ||
        !p.format || !p.channel_name || !p.attribute || !p.read || !p.last_error || !p.write) {
      why =
          path + ": not an ibr_oiio plugin of ABI version " + std::to_string(IBR_OIIO_ABI_VERSION);
      ::dlclose(h);
      continue;
    }
    loaded = p;
    return &loaded;
  }
  error = one_line(why);
  return fail(error);
}

std::string plugin_error(const Plugin& p) {
  return one_line(p.last_error());
}

// An open plugin image, closed on scope exit.
struct PluginImage {
  const Plugin* p = nullptr;
  ibr_oiio_image* image = nullptr;
  ImageInfo info;
  int type = 0;  // ibr_oiio_header_fn's type
  ~PluginImage() {
    if (image) p->close(image);
  }
};

// An image is a regular file (or a link to one): a folder or a device never reaches a codec
// (OpenImageIO tries every format on a folder, and a device may never end).
Status check_exists(const std::filesystem::path& path) {
  std::error_code ec;
  auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return fail(path.string() + ": no such file");
  if (std::filesystem::is_directory(status)) {
    return fail(path.string() + ": is a folder, not an image");
  }
  if (!std::filesystem::is_regular_file(status)) {
    return fail(path.string() + ": is not a regular file");
  }
  return {};
}

// Opens through the plugin and checks the header (the caller holds a QuietStderr).
Status plugin_open(const std::filesystem::path& path, PluginImage& out) {
  IBR_CHECK(check_exists(path));
  auto p = plugin();
  if (!p) {
    return fail(path.string() +
                ": unreadable image: not PNG or EXR, and the OpenImageIO plugin could not be "
                "loaded (" +
                p.error().message + ")");
  }
  out.p = *p;
  out.image = out.p->open(path.c_str(), g_max_image_mb.load());
  if (!out.image) return fail(path.string() + ": unreadable image: " + plugin_error(*out.p));
  ImageInfo& info = out.info;
  out.p->header(out.image, &info.width, &info.height, &info.channels, &out.type);
  IBR_CHECK(detail::check_decoded_size(path, info.width, info.height, info.channels));
  for (int c = 0; c < info.channels; ++c) {
    info.channel_names.push_back(out.p->channel_name(out.image, c));
  }
  info.is_float = out.type == 0;
  info.integer_max = out.type == 8 ? 255.0 : out.type == 16 ? 65535.0 : 1.0;
  info.format = out.p->format(out.image);
  const char* name = nullptr;
  const double* values = nullptr;
  int count = 0;
  for (int k = 0; out.p->attribute(out.image, k, &name, &values, &count); ++k) {
    info.numeric_attributes[name] = std::vector<double>(values, values + count);
  }
  return {};
}

Result<Image> plugin_read(const std::filesystem::path& path, PluginImage& in, int cb, int ce) {
  Image img(in.info.width, in.info.height, ce - cb);
  if (!in.p->read(in.image, cb, ce, img.pixels.data())) {
    return fail(path.string() + ": unreadable image: " + plugin_error(*in.p));
  }
  return img;
}

// ---- Dispatch --------------------------------------------------------------------------

enum class Kind { png, exr, other };

Result<Kind> sniff(const std::filesystem::path& path) {
  IBR_CHECK(check_exists(path));
  unsigned char head[8] = {};
  std::size_t n = 0;
  if (std::FILE* f = std::fopen(path.c_str(), "rbe")) {
    n = std::fread(head, 1, sizeof head, f);
    std::fclose(f);
  }
  if (detail::is_png_signature(head, n)) return Kind::png;
  if (detail::is_exr_magic(head, n)) return Kind::exr;
  return Kind::other;  // OpenImageIO says what it is (or why it is unreadable)
}

Status check_channel(const std::filesystem::path& path, const ImageInfo& info, int channel,
                     int& begin, int& end) {
  if (channel >= info.channels) {
    return fail(path.string() + ": has no channel " + std::to_string(channel));
  }
  begin = channel < 0 ? 0 : channel;
  end = channel < 0 ? info.channels : channel + 1;
  return {};
}

// The channels read_color_image decodes: R, G, B or the gray one.
Status color_channels(const ImageInfo& info, int& begin, int& end) {
  begin = 0;
  end = info.channels >= 3 ? 3 : 1;
  return {};
}

// Stored integer values (8- or 16-bit) to linear RGB: sRGB-decoded, gray expanded.
Image integers_to_linear_rgb(Image src, double integer_max) {
  if (integer_max == 255.0) {
    // A 256-entry table keeps 8-bit decoding exact and fast.
    float table[256];
    for (int k = 0; k < 256; ++k) table[k] = srgb_to_linear(k / 255.f);
    for (float& v : src.pixels) v = table[std::clamp(static_cast<int>(v), 0, 255)];
  } else {
    // OpenImageIO's uint16 -> float conversion is v * (1/65535) in float.
    const float scale = 1.0f / 65535.0f;
    for (float& v : src.pixels) v = srgb_to_linear(v * scale);
  }
  return src;
}

Image expand_gray(Image src) {
  if (src.channels == 3) return src;
  Image rgb(src.width, src.height, 3);
  for (std::size_t k = 0, n = static_cast<std::size_t>(src.width) * src.height; k < n; ++k) {
    rgb.pixels[3 * k] = rgb.pixels[3 * k + 1] = rgb.pixels[3 * k + 2] = src.pixels[k];
  }
  return rgb;
}

}  // namespace

namespace detail {

Status check_decoded_size(const std::filesystem::path& path, std::int64_t width,
                          std::int64_t height, std::int64_t channels) {
  if (width <= 0 || height <= 0 || channels <= 0) {
    return fail(path.string() + ": unreadable image: empty or invalid size");
  }
  if (width > kMaxImagePixels || height > kMaxImagePixels || width * height > kMaxImagePixels) {
    return fail(path.string() + ": image of " + std::to_string(width) + "x" +
                std::to_string(height) + " pixels exceeds the limit of " +
                std::to_string(kMaxImagePixels) + " pixels");
  }
  const std::int64_t limit = g_max_image_mb.load();
  if (channels > (std::int64_t(1) << 20)) channels = std::int64_t(1) << 20;  // no overflow
  const std::int64_t bytes = width * height * channels * 4;
  const std::int64_t mb = (bytes + (1 << 20) - 1) >> 20;  // rounded up
  if (bytes > (limit << 20)) {
    return fail(path.string() + ": a " + std::to_string(width) + "x" + std::to_string(height) +
                "x" + std::to_string(channels) + " image needs " + std::to_string(mb) +
                " MB decoded, over the limit of " + std::to_string(limit) +
                " MB (raise it with --max-image-mb)");
  }
  return {};
}

Result<std::string> load_oiio_plugin() {
  IBR_TRY(p, plugin());
  return p->path;
}

Result<ImageInfo> plugin_read_info(const std::filesystem::path& path) {
  QuietStderr quiet;
  PluginImage in;
  IBR_CHECK(plugin_open(path, in));
  return in.info;
}

Result<Image> plugin_read_raw(const std::filesystem::path& path, int channel) {
  QuietStderr quiet;
  PluginImage in;
  IBR_CHECK(plugin_open(path, in));
  int cb = 0, ce = 0;
  IBR_CHECK(check_channel(path, in.info, channel, cb, ce));
  IBR_TRY(img, plugin_read(path, in, cb, ce));
  if (!in.info.is_float) {
    // OpenImageIO normalizes integers to [0,1]; restore the stored integer values exactly.
    for (float& v : img.pixels) v = static_cast<float>(std::round(v * in.info.integer_max));
  }
  return img;
}

Result<Image> plugin_read_color(const std::filesystem::path& path) {
  QuietStderr quiet;
  PluginImage in;
  IBR_CHECK(plugin_open(path, in));
  int cb = 0, ce = 0;
  IBR_CHECK(color_channels(in.info, cb, ce));
  IBR_TRY(src, plugin_read(path, in, cb, ce));
  if (in.type == 8) {
    float table[256];
    for (int k = 0; k < 256; ++k) table[k] = srgb_to_linear(k / 255.f);
    for (float& v : src.pixels)
      v = table[std::clamp(static_cast<int>(std::lround(v * 255.f)), 0, 255)];
  } else if (!in.info.is_float) {
    for (float& v : src.pixels) v = srgb_to_linear(v);
  }
  return expand_gray(std::move(src));
}

Status plugin_write(const std::filesystem::path& path, const Image& image, int bits) {
  auto p = plugin();
  if (!p) return fail(path.string() + ": cannot write: " + p.error().message);
  QuietStderr quiet;
  if (!(*p)->write(path.c_str(), image.width, image.height, image.channels, image.pixels.data(),
                   bits)) {
    return fail(path.string() + ": cannot write: " + plugin_error(**p));
  }
  return {};
}

}  // namespace detail

float srgb_to_linear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float v) {
  v = std::clamp(v, 0.f, 1.f);
  return v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}

Result<ImageInfo> read_image_info(const std::filesystem::path& path) {
  try {
    IBR_TRY(kind, sniff(path));
    if (kind == Kind::png) return detail::read_png_info(path);
    if (kind == Kind::exr) return detail::read_exr_info(path);
    return detail::plugin_read_info(path);
  } catch (const std::exception& e) {
    return fail(path.string() + ": unreadable image: " + one_line(e.what()));
  }
}

Result<Image> read_image_raw(const std::filesystem::path& path, int channel) {
  try {
    IBR_TRY(kind, sniff(path));
    auto pick = [&](const ImageInfo& info, int& begin, int& end) {
      return check_channel(path, info, channel, begin, end);
    };
    if (kind == Kind::png) return detail::read_png(path, pick, nullptr);
    if (kind == Kind::exr) return detail::read_exr(path, pick, nullptr);
    return detail::plugin_read_raw(path, channel);
  } catch (const std::exception& e) {
    return fail(path.string() + ": unreadable image: " + one_line(e.what()));
  }
}

Result<Image> read_color_image(const std::filesystem::path& path) {
  try {
    IBR_TRY(kind, sniff(path));
    if (kind == Kind::png) {
      ImageInfo info;
      IBR_TRY(src, detail::read_png(path, color_channels, &info));
      return expand_gray(integers_to_linear_rgb(std::move(src), info.integer_max));
    }
    if (kind == Kind::exr) {
      IBR_TRY(src, detail::read_exr(path, color_channels, nullptr));
      return expand_gray(std::move(src));
    }
    return detail::plugin_read_color(path);
  } catch (const std::exception& e) {
    return fail(path.string() + ": unreadable image: " + one_line(e.what()));
  }
}

Status write_image(const std::filesystem::path& path, const Image& image,
                   const WriteOptions& options) {
  try {
    std::string ext = lower_ext(path);
    bool png = ext == ".png";
    if (!png && ext != ".exr") {
      return fail(path.string() + ": unsupported output format (use .png or .exr)");
    }
    if (image.width <= 0 || image.height <= 0 || image.channels <= 0) {
      return fail(path.string() + ": cannot write an empty image");
    }
    const std::size_t values =
        static_cast<std::size_t>(image.width) * image.height * image.channels;
    if (image.pixels.size() != values) {
      return fail(path.string() + ": cannot write: " + std::to_string(image.pixels.size()) +
                  " values for a " + std::to_string(image.width) + "x" +
                  std::to_string(image.height) + "x" + std::to_string(image.channels) + " image");
    }
    IBR_CHECK(check_writable_target(path));
    // Encoded in memory, then written by write_file_atomic, which checks every write, so a
    // failed write (file-size limit, full disk) never replaces the previous file.
    auto encoded =
        png ? detail::encode_png(image, options.png_bits)
            : detail::encode_exr(image, options.channel_names, options.double_attributes);
    if (!encoded) return fail(path.string() + ": cannot write: " + encoded.error().message);
    return write_file_atomic(path, *encoded);
  } catch (const std::exception& e) {
    return fail(path.string() + ": cannot write: " + one_line(e.what()));
  }
}

std::int64_t render_target_mb(int width, int height, bool with_ids) {
  const std::int64_t bytes = std::int64_t(width) * height * (16 + 4 + (with_ids ? 16 : 0));
  return (bytes + (1 << 20) - 1) >> 20;
}

Status check_render_targets(int width, int height, bool with_ids) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width <= 0 || height <= 0) return fail("render size " + size + " is empty");
  const std::int64_t bytes = std::int64_t(width) * height * (16 + 4 + (with_ids ? 16 : 0));
  const std::int64_t mb = render_target_mb(width, height, with_ids);
  const std::int64_t limit = g_max_image_mb.load();
  if (bytes > (limit << 20)) {
    return fail("a " + size + " render needs " + std::to_string(mb) +
                " MB of render targets, over the limit of " + std::to_string(limit) +
                " MB (raise it with --max-image-mb)");
  }
  return {};
}

void set_oiio_plugin_path(const std::filesystem::path& path) {
  plugin_path() = path;
}

void set_max_image_mb(std::int64_t mb) {
  g_max_image_mb = mb;
}

std::int64_t max_image_mb() {
  return g_max_image_mb.load();
}

}  // namespace ibr
