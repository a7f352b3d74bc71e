#include "core/image.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>

#include "core/file_io.hpp"

namespace ibr {
namespace {

namespace OIIO = OIIO_NAMESPACE;

// Some codecs (libpng) print their own line on stderr before OpenImageIO reports the error;
// ibr's errors are one line, so stderr is pointed at /dev/null while a codec runs. The tools
// do their image I/O on one thread.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// OpenImageIO messages may span lines; ibr errors are one line.
std::string one_line(std::string s) {
  for (char& ch : s) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "unknown error" : s;
}

std::string lower_ext(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

std::atomic<std::int64_t> g_max_image_mb{kDefaultMaxImageMB};

Result<std::unique_ptr<OIIO::ImageInput>> open_input(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return fail(path.string() + ": no such file");
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return fail(path.string() + ": unreadable image: " + one_line(OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    return fail(path.string() + ": unreadable image: empty or invalid size");
  }
  if (static_cast<std::int64_t>(spec.width) * spec.height > kMaxImagePixels) {
    return fail(path.string() + ": image of " + std::to_string(spec.width) + "x" +
                std::to_string(spec.height) + " pixels exceeds the limit of " +
                std::to_string(kMaxImagePixels) + " pixels");
  }
  const std::int64_t bytes = std::int64_t(spec.width) * spec.height * spec.nchannels * 4;
  const std::int64_t mb = (bytes + (1 << 20) - 1) >> 20;  // rounded up
  if (bytes > (g_max_image_mb.load() << 20)) {
    return fail(path.string() + ": a " + std::to_string(spec.width) + "x" +
                std::to_string(spec.height) + "x" + std::to_string(spec.nchannels) +
                " image needs " + std::to_string(mb) + " MB decoded, over the limit of " +
                std::to_string(g_max_image_mb.load()) + " MB (raise it with --max-image-mb)");
  }
  return in;
}

ImageInfo info_from_spec(const OIIO::ImageSpec& spec, const std::string& format) {
  ImageInfo info;
  info.width = spec.width;
  info.height = spec.height;
  info.channels = spec.nchannels;
  info.channel_names = spec.channelnames;
  info.is_float = spec.format.is_floating_point();
  info.integer_max = 1.0;
  if (spec.format == OIIO::TypeDesc::UINT8) info.integer_max = 255.0;
  if (spec.format == OIIO::TypeDesc::UINT16) info.integer_max = 65535.0;
  info.format = format;
  for (const auto& p : spec.extra_attribs) {
    OIIO::TypeDesc t = p.type();
    if (t.basetype != OIIO::TypeDesc::FLOAT && t.basetype != OIIO::TypeDesc::DOUBLE) continue;
    std::size_t n = t.basevalues() * static_cast<std::size_t>(p.nvalues());
    std::vector<double> values(n);
    for (std::size_t k = 0; k < n; ++k) {
      values[k] = t.basetype == OIIO::TypeDesc::FLOAT ? static_cast<const float*>(p.data())[k]
                                                      : static_cast<const double*>(p.data())[k];
    }
    info.numeric_attributes[p.name().string()] = std::move(values);
  }
  return info;
}

}  // namespace

float srgb_to_linear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float v) {
  v = std::clamp(v, 0.f, 1.f);
  return v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}

Result<ImageInfo> read_image_info(const std::filesystem::path& path) {
  IBR_TRY(in, open_input(path));
  ImageInfo info = info_from_spec(in->spec(), in->format_name());
  in->close();
  return info;
}

Result<Image> read_image_raw(const std::filesystem::path& path, int channel) {
  IBR_TRY(in, open_input(path));
  const OIIO::ImageSpec& spec = in->spec();
  ImageInfo info = info_from_spec(spec, in->format_name());
  if (channel >= spec.nchannels) {
    return fail(path.string() + ": has no channel " + std::to_string(channel));
  }
  int cb = channel < 0 ? 0 : channel, ce = channel < 0 ? spec.nchannels : channel + 1;
  Image img(spec.width, spec.height, ce - cb);
  QuietStderr quiet;
  if (!in->read_image(0, 0, cb, ce, OIIO::TypeDesc::FLOAT, img.pixels.data())) {
    return fail(path.string() + ": unreadable image: " + one_line(in->geterror()));
  }
  in->close();
  if (!info.is_float) {
    // OpenImageIO normalizes integers to [0,1]; restore the stored integer values exactly.
    for (float& v : img.pixels) v = static_cast<float>(std::round(v * info.integer_max));
  }
  return img;
}

Result<Image> read_color_image(const std::filesystem::path& path) {
  IBR_TRY(in, open_input(path));
  const OIIO::ImageSpec& spec = in->spec();
  bool is_float = spec.format.is_floating_point();
  int nch = std::min(spec.nchannels, spec.nchannels >= 3 ? 3 : 1);
  Image src(spec.width, spec.height, nch);
  QuietStderr quiet;
  if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, src.pixels.data())) {
    return fail(path.string() + ": unreadable image: " + one_line(in->geterror()));
  }
  in->close();
  if (spec.format == OIIO::TypeDesc::UINT8) {
    // A 256-entry table keeps 8-bit decoding exact and fast.
    float table[256];
    for (int k = 0; k < 256; ++k) table[k] = srgb_to_linear(k / 255.f);
    for (float& v : src.pixels)
      v = table[std::clamp(static_cast<int>(std::lround(v * 255.f)), 0, 255)];
  } else if (!is_float) {
    for (float& v : src.pixels) v = srgb_to_linear(v);
  }
  if (nch == 3) return src;
  Image rgb(spec.width, spec.height, 3);
  for (std::size_t k = 0, n = static_cast<std::size_t>(spec.width) * spec.height; k < n; ++k) {
    rgb.pixels[3 * k] = rgb.pixels[3 * k + 1] = rgb.pixels[3 * k + 2] = src.pixels[k];
  }
  return rgb;
}

Status write_image(const std::filesystem::path& path, const Image& image,
                   const WriteOptions& options) {
  std::string ext = lower_ext(path);
  bool png = ext == ".png";
  if (!png && ext != ".exr") {
    return fail(path.string() + ": unsupported output format (use .png or .exr)");
  }
  if (image.width <= 0 || image.height <= 0 || image.channels <= 0) {
    return fail(path.string() + ": cannot write an empty image");
  }
  IBR_CHECK(check_writable_target(path));
  // Encoded in memory, then written by write_file_atomic, which checks every write:
  // OpenImageIO's PNG writer ignores a failed write (file-size limit, full disk), and the
  // truncated file would replace the previous one.
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput proxy(encoded);
  Status encoding = [&]() -> Status {
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) return fail(path.string() + ": cannot write: " + one_line(OIIO::geterror()));
    OIIO::ImageSpec spec(image.width, image.height, image.channels,
                         png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    if (!options.channel_names.empty()) spec.channelnames = options.channel_names;
    if (!png) {
      spec.attribute("compression", "zip");
      // OpenImageIO stamps EXRs with the current time unless given one; outputs must be
      // the same bytes for the same inputs.
      spec.attribute("DateTime", "1970:01:01 00:00:00");
      for (const auto& [name, v] : options.double_attributes) {
        if (v.size() == 3) {
          spec.attribute(name, OIIO::TypeDesc(OIIO::TypeDesc::DOUBLE, OIIO::TypeDesc::VEC3),
                         v.data());
        } else if (v.size() == 9) {
          spec.attribute(name, OIIO::TypeDesc(OIIO::TypeDesc::DOUBLE, OIIO::TypeDesc::MATRIX33),
                         v.data());
        } else {
          spec.attribute(name, OIIO::TypeDesc(OIIO::TypeDesc::DOUBLE, int(v.size())), v.data());
        }
      }
    }
    OIIO::Filesystem::IOProxy* io = &proxy;
    spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &io);
    if (!out->open(path.string(), spec)) {
      return fail(path.string() + ": cannot write: " + one_line(out->geterror()));
    }
    bool ok;
    if (png) {
      // Alpha (the last channel of 2- and 4-channel images) is linear; color is sRGB.
      int nc = image.channels;
      int alpha = (nc == 2 || nc == 4) ? nc - 1 : -1;
      std::vector<unsigned char> bytes(image.pixels.size());
      for (std::size_t k = 0; k < bytes.size(); ++k) {
        float v = image.pixels[k];
        v = static_cast<int>(k % nc) == alpha ? std::clamp(v, 0.f, 1.f) : linear_to_srgb(v);
        bytes[k] = static_cast<unsigned char>(std::lround(v * 255.f));
      }
      ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    } else {
      ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
    }
    ok = out->close() && ok;
    if (!ok) return fail(path.string() + ": cannot write: " + one_line(out->geterror()));
    return {};
  }();
  IBR_CHECK(encoding);
  return write_file_atomic(
      path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

void set_max_image_mb(std::int64_t mb) {
  g_max_image_mb = mb;
  OIIO::attribute("limits:imagesize_MB", int(std::min<std::int64_t>(mb, 1 << 30)));
}

std::int64_t max_image_mb() { return g_max_image_mb.load(); }

}  // namespace ibr
