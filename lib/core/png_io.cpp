// PNG reading and writing with libpng (png_io.hpp), replacing OpenImageIO's PNG plugin with
// the same pixels: every PNG kind (gray, gray+alpha, RGB, RGBA, palette, 1/2/4/8/16-bit,
// interlaced, tRNS) is expanded to 8 or 16 bits per channel, and 2- and 4-channel files have
// their color associated with alpha the way OpenImageIO 2.4 does (its test compares the two
// bit for bit). Contract: libpng never prints (error and warning handlers of our own; errors
// longjmp out of the two small functions that call into libpng and hold no C++ objects); no
// exception leaves; every error is one line naming the file. Thread-safe: no shared state.
#include "core/png_io.hpp"

#include <png.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <vector>

#include "core/image_detail.hpp"

namespace ibr::detail {

// zlib level and filter, chosen for speed. Encode time and size relative to libpng's default
// (level 6, adaptive filters), measured on this project's 2-core build machine (medians of
// 5-9 runs; times include the ~20 ms of quantizing a 1024x1024 RGBA float image):
//   setting      render RGBA 1024²   ibr-synth ref RGB 1024²   photo RGB 720x477
//                time  size          time  size                time  size
//   1 NONE       0.39  1.50          0.39  1.35                0.42  1.36
//   1 SUB        0.41  1.49          0.42  1.48                0.40  1.15
//   1 UP         0.40  1.35          0.41  1.47                0.40  1.18   <- chosen
//   1 PAETH      0.46  1.42          0.47  1.49                0.44  1.07
//   1 all        0.58  1.35          0.61  1.49                0.48  1.07
//   2 NONE       0.40  1.37          0.38  1.25                0.45  1.36
//   3 NONE       0.42  1.27          0.39  1.18                0.43  1.35
//   4 NONE       0.46  1.06          0.45  0.96                0.48  1.38
//   4 UP         0.51  1.07          0.51  1.16                0.57  1.15
//   4 PAETH      0.57  1.13          0.57  1.14                0.64  1.01
//   6 all        1.00  1.00          1.00  1.00                1.00  1.00
//   (= 100 ms, 183 KB; 71 ms, 142 KB; 117 ms, 649 KB)
// Level 1 is the fast tier (levels 1-3 are zlib's deflate_fast); among its filters UP is as
// fast as NONE and the most even in size over synthetic and photographic content. The
// OpenImageIO writer it replaces took 108 ms in write_image for the render (level 6,
// adaptive); this takes 42 ms, for 1.36x the bytes.
constexpr int kPngZlibLevel = 1;
constexpr int kPngFilters = PNG_FILTER_UP;

namespace {

// State shared with libpng's callbacks. Plain data only: errors longjmp over it.
struct PngIo {
  std::FILE* file = nullptr;
  std::string* out = nullptr;  // write: the encoded bytes
  bool eof = false;
  char message[200] = {};
};

void on_error(png_structp png, png_const_charp msg) {
  auto* io = static_cast<PngIo*>(png_get_error_ptr(png));
  if (io && io->message[0] == '\0') {
    std::snprintf(io->message, sizeof io->message, "%s", msg ? msg : "libpng error");
  }
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // warnings are not errors; never printed

void read_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  if (std::fread(data, 1, length, io->file) != length) {
    io->eof = !std::ferror(io->file);
    png_error(png, io->eof ? "unexpected end of file" : "read error");
  }
}

void write_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  try {
    io->out->append(reinterpret_cast<const char*>(data), length);
  } catch (...) {  // no exception may cross libpng's C frames
    png_error(png, "out of memory");
  }
}

void flush_bytes(png_structp) {}

// What the header says after the expansions ibr asks for.
struct PngHeader {
  png_uint_32 width = 0, height = 0;
  int bits = 8;       // 8 or 16 after expansion
  int channels = 0;   // 1..4 after expansion
  float gamma = 1.f;  // OpenImageIO's "oiio:Gamma": 1 / gAMA rounded to 0.01, else 1
  png_size_t rowbytes = 0;
};

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  }
};

// Reads the signature and the header and sets up the expansions. Returns false on a libpng
// error (io.message says which). No C++ object lives in this frame.
bool read_header(png_structp png, png_infop info, PngHeader* h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (depth == 16) png_set_swap(png);  // host order (x86 is little-endian)
  png_set_interlace_handling(png);
  double file_gamma = 0.0;
  int intent = 0;
  if (png_get_sRGB(png, info, &intent)) {
    h->gamma = 1.f;  // OpenImageIO: color space sRGB, no "oiio:Gamma"
  } else if (png_get_gAMA(png, info, &file_gamma) && file_gamma > 0.0) {
    float g = static_cast<float>(1.0 / file_gamma);
    h->gamma = std::roundf(100.0f * g) / 100.0f;  // as OpenImageIO rounds it
  }
  png_read_update_info(png, info);
  h->width = png_get_image_width(png, info);
  h->height = png_get_image_height(png, info);
  h->bits = png_get_bit_depth(png, info);
  h->channels = png_get_channels(png, info);
  h->rowbytes = png_get_rowbytes(png, info);
  return true;
}

bool read_rows(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  return true;
}

// The chunks after the pixels (to IEND). Their errors are ignored: every pixel is decoded.
void read_end(png_structp png) {
  if (setjmp(png_jmpbuf(png))) return;
  png_read_end(png, nullptr);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

std::string unreadable(const std::filesystem::path& path, const PngIo& io) {
  std::string what = io.message[0] ? io.message : "libpng error";
  return path.string() + ": unreadable image: PNG: " + one_line(what);
}

// Opens and reads the header; `structs` and `file` keep the state for reading the rows.
Result<PngHeader> open_png(const std::filesystem::path& path, ReadStructs& s,
                           std::unique_ptr<std::FILE, FileCloser>& file, PngIo& io) {
  file.reset(std::fopen(path.c_str(), "rbe"));
  if (!file) {
    return fail(path.string() + ": unreadable image: cannot open: " + std::strerror(errno));
  }
  io.file = file.get();
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io, on_error, on_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.png || !s.info) return fail(path.string() + ": unreadable image: out of memory");
  png_set_read_fn(s.png, &io, read_bytes);
  PngHeader h;
  if (!read_header(s.png, s.info, &h)) return fail(unreadable(path, io));
  if (h.channels < 1 || h.channels > 4 || (h.bits != 8 && h.bits != 16)) {
    return fail(path.string() + ": unreadable image: PNG: unsupported pixel layout");
  }
  IBR_CHECK(check_decoded_size(path, h.width, h.height, h.channels));
  return h;
}

ImageInfo info_of(const PngHeader& h) {
  static const std::vector<std::string> names[4] = {
      {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  ImageInfo info;
  info.width = static_cast<int>(h.width);
  info.height = static_cast<int>(h.height);
  info.channels = h.channels;
  info.channel_names = names[h.channels - 1];
  info.is_float = false;
  info.integer_max = h.bits == 16 ? 65535.0 : 255.0;
  info.format = "png";
  return info;
}

// OpenImageIO 2.4's PNGInput::associateAlpha, on one row of stored values.
template <class T>
void associate_alpha(T* data, std::size_t pixels, int channels, float gamma) {
  const int alpha = channels - 1;
  constexpr unsigned max = std::numeric_limits<T>::max();
  if (gamma == 1.f) {
    for (std::size_t x = 0; x < pixels; ++x, data += channels) {
      for (int c = 0; c < alpha; ++c) {
        unsigned f = data[c];
        data[c] = static_cast<T>((f * data[alpha]) / max);
      }
    }
  } else {
    const float inv_max = 1.0f / max;
    for (std::size_t x = 0; x < pixels; ++x, data += channels) {
      float a = std::pow(data[alpha] * inv_max, gamma);
      for (int c = 0; c < alpha; ++c) data[c] = static_cast<T>(data[c] * a);
    }
  }
}

template <class T>
void to_float(const BigVector<unsigned char>& buf, const PngHeader& h, int cb, int ce, Image& img) {
  const int nc = h.channels;
  for (png_uint_32 y = 0; y < h.height; ++y) {
    const T* row = reinterpret_cast<const T*>(buf.data() + y * h.rowbytes);
    float* out = img.pixels.data() + std::size_t(y) * h.width * (ce - cb);
    for (png_uint_32 x = 0; x < h.width; ++x) {
      for (int c = cb; c < ce; ++c) *out++ = static_cast<float>(row[std::size_t(x) * nc + c]);
    }
  }
}

}  // namespace

bool is_png_signature(const unsigned char* bytes, std::size_t n) {
  return n >= 8 && png_sig_cmp(bytes, 0, 8) == 0;
}

Result<ImageInfo> read_png_info(const std::filesystem::path& path) {
  ReadStructs s;
  std::unique_ptr<std::FILE, FileCloser> file;
  PngIo io;
  IBR_TRY(h, open_png(path, s, file, io));
  return info_of(h);
}

Result<Image> read_png(const std::filesystem::path& path, const ChannelPick& pick,
                       ImageInfo* info) {
  try {
    ReadStructs s;
    std::unique_ptr<std::FILE, FileCloser> file;
    PngIo io;
    IBR_TRY(h, open_png(path, s, file, io));
    const ImageInfo header = info_of(h);
    if (info) *info = header;
    int cb = 0, ce = h.channels;
    IBR_CHECK(pick(header, cb, ce));
    BigVector<unsigned char> buf(h.rowbytes * h.height);
    std::vector<png_bytep> rows(h.height);
    for (png_uint_32 y = 0; y < h.height; ++y) rows[y] = buf.data() + y * h.rowbytes;
    if (!read_rows(s.png, rows.data())) return fail(unreadable(path, io));
    read_end(s.png);
    if (h.channels == 2 || h.channels == 4) {
      for (png_uint_32 y = 0; y < h.height; ++y) {
        if (h.bits == 16) {
          associate_alpha(reinterpret_cast<std::uint16_t*>(rows[y]), h.width, h.channels, h.gamma);
        } else {
          associate_alpha(rows[y], h.width, h.channels, h.gamma);
        }
      }
    }
    Image img(static_cast<int>(h.width), static_cast<int>(h.height), ce - cb);
    if (h.bits == 16) {
      to_float<std::uint16_t>(buf, h, cb, ce, img);
    } else {
      to_float<std::uint8_t>(buf, h, cb, ce, img);
    }
    return img;
  } catch (const std::bad_alloc&) {
    return fail(path.string() + ": unreadable image: out of memory");
  }
}

namespace {

struct WriteStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~WriteStructs() {
    if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
  }
};

bool write_png(png_structp png, png_infop info, png_uint_32 w, png_uint_32 h, int bits, int type,
               int level, int filters, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, w, h, bits, type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, filters);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

// Quantizes one value to 0..max: color sRGB-encoded (or linear for 16-bit data), alpha linear.
inline unsigned quantize(float v, bool srgb, unsigned max) {
  v = srgb ? linear_to_srgb(v) : std::clamp(v, 0.f, 1.f);
  return static_cast<unsigned>(std::lround(v * static_cast<float>(max)));
}

// 8-bit sRGB encoding without a pow per value: threshold[k] is the smallest float that
// quantize(·, true, 255) maps to k or more (found by bisection over the floats' bit patterns,
// quantize being monotonic), so the code of v is the number of thresholds <= v — the same
// byte as quantize gives, for every float (NaN gives 0, as lround's result cast did). The
// code of the smallest float of v's bucket (its bit pattern's top 16 bits: 1/128 of an
// octave, at most one code wide on this curve) starts a scan that takes at most two steps,
// taken without branches (threshold_[256] is infinite, so a step past 255 is never taken).
class Srgb8Encoder {
 public:
  Srgb8Encoder() {
    threshold_[0] = 0.f;
    threshold_[256] = std::numeric_limits<float>::infinity();
    for (unsigned k = 1; k < 256; ++k) {
      std::uint32_t lo = 0, hi = std::bit_cast<std::uint32_t>(1.f);  // f(lo) < k <= f(hi)
      while (hi - lo > 1) {
        std::uint32_t mid = lo + (hi - lo) / 2;
        (quantize(std::bit_cast<float>(mid), true, 255) >= k ? hi : lo) = mid;
      }
      threshold_[k] = std::bit_cast<float>(hi);
    }
    for (std::uint32_t b = 0; b < kBuckets; ++b) {
      const float v = std::bit_cast<float>(b << 16);
      unsigned k = 0;
      while (k < 255 && threshold_[k + 1] <= v) ++k;
      bucket_[b] = std::uint8_t(k);
    }
  }
  unsigned operator()(float v) const {
    v = v > 0.f ? v : 0.f;                          // also NaN: 0
    v = v < threshold_[255] ? v : threshold_[255];  // 255 and above: 255 (threshold < 1)
    unsigned k = bucket_[std::bit_cast<std::uint32_t>(v) >> 16];  // v < 1: in the table
    k += threshold_[k + 1] <= v;
    k += threshold_[k + 1] <= v;
    return k;
  }

 private:
  static constexpr std::uint32_t kBuckets = (0x3F800000u >> 16) + 1;  // floats in [0, 1]
  float threshold_[257];
  std::uint8_t bucket_[kBuckets];
};

const Srgb8Encoder& srgb8() {
  static const Srgb8Encoder encoder;  // thread-safe initialization
  return encoder;
}

// encode_png's 8-bit pixels of an NC-channel image into `out` (rows packed): color by `enc`,
// alpha (the last of 2 or 4) linear, color divided by alpha as there.
template <int NC>
void quantize8(const Image& image, const Srgb8Encoder& enc, unsigned char* out) {
  constexpr int alpha = (NC == 2 || NC == 4) ? NC - 1 : -1;
  const float* v = image.pixels.data();
  const std::size_t n = std::size_t(image.width) * image.height;
  for (std::size_t p = 0; p < n; ++p, v += NC, out += NC) {
    if constexpr (alpha < 0) {
      for (int c = 0; c < NC; ++c) out[c] = static_cast<unsigned char>(enc(v[c]));
    } else {
      // Alpha is mostly exactly 0 or 1: no rounding call for those.
      const float av = v[alpha];
      const unsigned a = av == 1.f ? 255u : av == 0.f ? 0u : quantize(av, false, 255);
      for (int c = 0; c < alpha; ++c) {
        unsigned k = enc(v[c]);
        if (a != 0 && a != 255) k = std::min(255u, k * 255 / a);  // OpenImageIO 2.4's
        out[c] = static_cast<unsigned char>(k);
      }
      out[alpha] = static_cast<unsigned char>(a);
    }
  }
}

}  // namespace

Result<std::string> encode_png(const Image& image, int bits) {
  return encode_png(image, bits, kPngZlibLevel, kPngFilters);
}

Result<std::string> encode_png(const Image& image, int bits, int zlib_level, int filters) {
  const int nc = image.channels;
  if (nc < 1 || nc > 4) {
    return fail("PNG does not support " + std::to_string(nc) + "-channel images");
  }
  if (bits != 8 && bits != 16) return fail("PNG bits must be 8 or 16");
  try {
    const unsigned max = bits == 16 ? 65535u : 255u;
    const int alpha = (nc == 2 || nc == 4) ? nc - 1 : -1;
    const bool data16 = bits == 16 && nc == 1;
    const std::size_t w = image.width, h = image.height;
    const std::size_t rowbytes = w * nc * (bits / 8);
    BigVector<unsigned char> buf(rowbytes * h);
    std::vector<png_bytep> rows(h);
    for (std::size_t y = 0; y < h; ++y) rows[y] = buf.data() + y * rowbytes;
    if (bits == 8) {
      using Quantize8 = void (*)(const Image&, const Srgb8Encoder&, unsigned char*);
      static constexpr Quantize8 by_channels[4] = {quantize8<1>, quantize8<2>, quantize8<3>,
                                                   quantize8<4>};
      by_channels[nc - 1](image, srgb8(), buf.data());
    }
    unsigned px[4];
    for (std::size_t y = 0; y < h && bits == 16; ++y) {  // 16 bits: big-endian values
      unsigned char* row = rows[y];
      for (std::size_t x = 0; x < w; ++x) {
        const float* v = image.pixels.data() + (y * w + x) * nc;
        for (int c = 0; c < nc; ++c) {
          if (c == alpha) {  // alpha is mostly exactly 0 or 1: no rounding call for those
            px[c] = v[c] == 1.f ? max : v[c] == 0.f ? 0 : quantize(v[c], false, max);
          } else {
            px[c] = quantize(v[c], !data16, max);
          }
        }
        if (alpha >= 0 && px[alpha] != 0 && px[alpha] != max) {
          // OpenImageIO 2.4's PNG writer takes color as associated and divides it by alpha
          // (a no-op for an opaque pixel).
          for (int c = 0; c < alpha; ++c) px[c] = std::min(max, px[c] * max / px[alpha]);
        }
        for (int c = 0; c < nc; ++c) {
          *row++ = static_cast<unsigned char>(px[c] >> 8);
          *row++ = static_cast<unsigned char>(px[c] & 0xff);
        }
      }
    }
    static const int types[4] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                 PNG_COLOR_TYPE_RGB_ALPHA};
    std::string out;
    out.reserve(rowbytes * h / 4 + 1024);
    PngIo io;
    io.out = &out;
    WriteStructs s;
    s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &io, on_error, on_warning);
    if (s.png) s.info = png_create_info_struct(s.png);
    if (!s.png || !s.info) return fail("out of memory");
    png_set_write_fn(s.png, &io, write_bytes, flush_bytes);
    if (!write_png(s.png, s.info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), bits,
                   types[nc - 1], zlib_level, filters, rows.data())) {
      return fail(std::string("PNG: ") + (io.message[0] ? io.message : "libpng error"));
    }
    return out;
  } catch (const std::bad_alloc&) {
    return fail("out of memory");
  }
}

}  // namespace ibr::detail
