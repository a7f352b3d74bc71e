// OpenEXR reading and writing with OpenEXR 3.1's C++ API (exr_io.hpp), replacing OpenImageIO's
// OpenEXR plugin with the same channels, order and pixels. The C++ API (Imf::InputFile /
// Imf::OutputFile over an Imf::IStream / Imf::OStream), not OpenEXRCore, because in 3.1 it is
// the complete path: every compression, tiled and scanline files, half/uint -> float
// conversion in the frame buffer, its thread pool for the chunks; it is what OpenImageIO 2.4
// itself reads with, so the messages of damaged files stay the same ("Unexpected end of
// file", "Data decompression (zlib) failed"). Core would mean hand-driving the decode
// pipeline and the conversions for no gain here.
// Contract: the header is parsed on its own first and checked against the size limit before
// OpenEXR allocates line buffers or ibr allocates pixels; every exception is caught inside
// the function that called OpenEXR; errors are one line naming the file. Thread-safe: no
// state but OpenEXR's global thread pool (set once; results do not depend on it).
#include "core/exr_io.hpp"

#include <OpenEXR/IexBaseExc.h>
#include <OpenEXR/ImfBoxAttribute.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfChromaticitiesAttribute.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFloatVectorAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfThreading.h>
#include <OpenEXR/ImfVecAttribute.h>
#include <OpenEXR/ImfVersion.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <set>

#include "core/exr_memory.hpp"
#include "core/image_detail.hpp"
#include "core/thread_pool.hpp"

namespace ibr::detail {
namespace {

bool iequals(const std::string& a, const char* b) {
  std::size_t n = std::strlen(b);
  if (a.size() != n) return false;
  for (std::size_t k = 0; k < n; ++k) {
    unsigned char x = a[k], y = b[k];
    if (x >= 'A' && x <= 'Z') x += 'a' - 'A';
    if (y >= 'A' && y <= 'Z') y += 'a' - 'A';
    if (x != y) return false;
  }
  return true;
}

// OpenImageIO 2.4 (exrinput.cpp, ChanNameHolder): the sort priority of reserved suffixes.
int special_index(const std::string& suffix, bool xyz) {
  static const char* const normal[] = {"R",    "Red",  "G",  "Green", "B",     "Blue",  "Y",
                                       "real", "imag", "A",  "Alpha", "AR",    "RA",    "AG",
                                       "GA",   "AB",   "BA", "Z",     "Depth", "Zback", nullptr};
  static const char* const with_xyz[] = {"R",  "Red",  "G",    "Green", "B",     "Blue", "X",  "Y",
                                         "Z",  "real", "imag", "A",     "Alpha", "AR",   "RA", "AG",
                                         "GA", "AB",   "BA",   "Depth", "Zback", nullptr};
  const char* const* table = xyz ? with_xyz : normal;
  for (int i = 0; table[i]; ++i) {
    if (iequals(suffix, table[i])) return i;
  }
  return 10000;
}

std::string unreadable(const std::filesystem::path& path, const std::string& what) {
  return path.string() + ": unreadable image: " + one_line(what);
}

// OpenImageIO's names for the standard attributes it renames (exr_tag_to_oiio_std).
std::string attribute_name(const std::string& exr) {
  static const std::pair<const char*, const char*> renames[] = {
      {"pixelAspectRatio", "PixelAspectRatio"},
      {"expTime", "ExposureTime"},
      {"aperture", "FNumber"},
      {"xDensity", "XResolution"},
      {"worldToCamera", "worldtocamera"},
      {"worldToNDC", "worldtoscreen"}};
  for (const auto& [from, to] : renames) {
    if (exr == from) return to;
  }
  return exr;
}

template <class M>
std::vector<double> flatten_matrix(const M& m, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) v.push_back(m[i][j]);
  }
  return v;
}

// The values of a float- or double-typed attribute; empty for the other types.
std::vector<double> numeric_values(const Imf::Attribute& a) {
  const std::string type = a.typeName();
  if (type == "float") return {static_cast<const Imf::FloatAttribute&>(a).value()};
  if (type == "double") return {static_cast<const Imf::DoubleAttribute&>(a).value()};
  if (type == "v2f") {
    auto v = static_cast<const Imf::V2fAttribute&>(a).value();
    return {v.x, v.y};
  }
  if (type == "v2d") {
    auto v = static_cast<const Imf::V2dAttribute&>(a).value();
    return {v.x, v.y};
  }
  if (type == "v3f") {
    auto v = static_cast<const Imf::V3fAttribute&>(a).value();
    return {v.x, v.y, v.z};
  }
  if (type == "v3d") {
    auto v = static_cast<const Imf::V3dAttribute&>(a).value();
    return {v.x, v.y, v.z};
  }
  if (type == "m33f") return flatten_matrix(static_cast<const Imf::M33fAttribute&>(a).value(), 3);
  if (type == "m33d") return flatten_matrix(static_cast<const Imf::M33dAttribute&>(a).value(), 3);
  if (type == "m44f") return flatten_matrix(static_cast<const Imf::M44fAttribute&>(a).value(), 4);
  if (type == "m44d") return flatten_matrix(static_cast<const Imf::M44dAttribute&>(a).value(), 4);
  if (type == "box2f") {
    auto b = static_cast<const Imf::Box2fAttribute&>(a).value();
    return {b.min.x, b.min.y, b.max.x, b.max.y};
  }
  if (type == "floatvector") {
    const auto& v = static_cast<const Imf::FloatVectorAttribute&>(a).value();
    return std::vector<double>(v.begin(), v.end());
  }
  if (type == "chromaticities") {
    auto c = static_cast<const Imf::ChromaticitiesAttribute&>(a).value();
    return {c.red.x, c.red.y, c.green.x, c.green.y, c.blue.x, c.blue.y, c.white.x, c.white.y};
  }
  return {};
}

struct ParsedHeader {
  Imf::Header header;
  std::vector<std::string> order;  // channel names, OpenImageIO's order
  int width = 0, height = 0;
};

// Reads the magic, version and first header from `is` (at its start) and checks them and
// the size limit. Throws OpenEXR's exceptions (the caller catches).
Result<ParsedHeader> parse_header(const std::filesystem::path& path, Imf::IStream& is) {
  char start[8];
  is.read(start, 8);
  if (!Imf::isImfMagic(start)) return fail(unreadable(path, "not an OpenEXR file"));
  int version = static_cast<unsigned char>(start[4]) | static_cast<unsigned char>(start[5]) << 8 |
                static_cast<unsigned char>(start[6]) << 16 |
                static_cast<unsigned char>(start[7]) << 24;
  if (Imf::getVersion(version) != Imf::EXR_VERSION || !Imf::supportsFlags(Imf::getFlags(version))) {
    return fail(unreadable(path, "unsupported OpenEXR version or flags"));
  }
  ParsedHeader p;
  p.header.readFrom(is, version);
  const Imath::Box2i dw = p.header.dataWindow();
  const std::int64_t w = std::int64_t(dw.max.x) - dw.min.x + 1;
  const std::int64_t h = std::int64_t(dw.max.y) - dw.min.y + 1;
  std::vector<std::string> names;
  for (auto c = p.header.channels().begin(); c != p.header.channels().end(); ++c) {
    if (c.channel().xSampling != 1 || c.channel().ySampling != 1) {
      return fail(unreadable(
          path, std::string("subsampled channels are not supported (") + c.name() + ")"));
    }
    names.push_back(c.name());
  }
  IBR_CHECK(check_decoded_size(path, w, h, static_cast<std::int64_t>(names.size())));
  p.order = exr_channel_order(names);
  p.width = static_cast<int>(w);
  p.height = static_cast<int>(h);
  return p;
}

ImageInfo info_of(const ParsedHeader& p) {
  ImageInfo info;
  info.width = p.width;
  info.height = p.height;
  info.channels = static_cast<int>(p.order.size());
  info.channel_names = p.order;
  info.is_float = true;
  info.integer_max = 1.0;
  info.format = "openexr";
  for (auto a = p.header.begin(); a != p.header.end(); ++a) {
    std::vector<double> v = numeric_values(a.attribute());
    if (!v.empty()) info.numeric_attributes[attribute_name(a.name())] = std::move(v);
  }
  return info;
}

// An Imf::IStream over a FILE*, that says "Unexpected end of file." of a file cut short as
// OpenImageIO's stream did (Imf::StdIFStream says "Early end of file: read ...").
class FileIStream : public Imf::IStream {
 public:
  explicit FileIStream(const std::filesystem::path& path)
      : Imf::IStream(path.c_str()), file_(std::fopen(path.c_str(), "rbe")) {
    if (!file_) throw Iex::InputExc(std::string("cannot open: ") + std::strerror(errno));
  }
  ~FileIStream() override { std::fclose(file_); }
  FileIStream(const FileIStream&) = delete;
  FileIStream& operator=(const FileIStream&) = delete;
  bool read(char c[], int n) override {
    if (n < 0 || std::fread(c, 1, static_cast<std::size_t>(n), file_) != std::size_t(n)) {
      if (std::ferror(file_)) throw Iex::InputExc("read error");
      throw Iex::InputExc("Unexpected end of file.");
    }
    return true;
  }
  std::uint64_t tellg() override { return static_cast<std::uint64_t>(::ftello(file_)); }
  void seekg(std::uint64_t pos) override {
    if (::fseeko(file_, static_cast<off_t>(pos), SEEK_SET) != 0) {
      throw Iex::InputExc("cannot seek");
    }
  }
  void clear() override { std::clearerr(file_); }

 private:
  std::FILE* file_;
};


// OpenImageIO's default channel names: Y alone, else R, G, B, A, channel4, ...
std::string default_channel_name(int c, int channels) {
  if (channels == 1) return std::string(1, 'Y');
  if (c < 4) return std::string(1, "RGBA"[c]);
  return "channel" + std::to_string(c);
}

}  // namespace

bool is_exr_magic(const unsigned char* bytes, std::size_t n) {
  return n >= 4 && bytes[0] == 0x76 && bytes[1] == 0x2f && bytes[2] == 0x31 && bytes[3] == 0x01;
}

std::atomic<int> g_exr_threads{-1};  // set_exr_threads()'s (core/image.hpp); -1: not set

int exr_threads() {
  static std::once_flag once;
  static int threads = 0;
  std::call_once(once, [] {
    int n = g_exr_threads.load();
    if (n < 0) n = hardware_threads() == 1 ? 0 : hardware_threads();
    threads = std::clamp(n, 0, 64);
    try {
      Imf::setGlobalThreadCount(threads);
    } catch (...) {
      threads = 0;  // no pool: the calling thread does the work
    }
  });
  return threads;
}

std::vector<std::string> exr_channel_order(const std::vector<std::string>& names) {
  struct Chan {
    std::string full, layer, suffix;
    int special = 10000;
  };
  std::vector<Chan> chans;
  for (const auto& n : names) {
    Chan c;
    c.full = n;
    std::size_t dot = n.rfind('.');
    c.layer = dot == std::string::npos ? "" : n.substr(0, dot + 1);
    c.suffix = dot == std::string::npos ? n : n.substr(dot + 1);
    chans.push_back(std::move(c));
  }
  std::set<std::string> layers;
  for (const auto& c : chans) layers.insert(c.layer);
  for (const auto& layer : layers) {
    bool x = false, yz = false;
    for (const auto& c : chans) {
      if (c.layer != layer) continue;
      x = x || iequals(c.suffix, "X");
      yz = yz || iequals(c.suffix, "Y") || iequals(c.suffix, "Z");
    }
    for (auto& c : chans) {
      if (c.layer == layer) c.special = special_index(c.suffix, x && yz);
    }
  }
  std::sort(chans.begin(), chans.end(), [](const Chan& a, const Chan& b) {
    if (a.layer != b.layer) return a.layer < b.layer;
    if (a.special != b.special) return a.special < b.special;
    return a.suffix < b.suffix;
  });
  std::vector<std::string> out;
  for (auto& c : chans) out.push_back(std::move(c.full));
  return out;
}

Result<ImageInfo> read_exr_info(const std::filesystem::path& path) {
  try {
    FileIStream is(path);
    IBR_TRY(p, parse_header(path, is));
    return info_of(p);
  } catch (const std::exception& e) {
    return fail(unreadable(path, e.what()));
  } catch (...) {
    return fail(unreadable(path, "unknown OpenEXR error"));
  }
}

Result<Image> read_exr(const std::filesystem::path& path, const ChannelPick& pick,
                       ImageInfo* info) {
  try {
    FileIStream is(path);
    IBR_TRY(p, parse_header(path, is));
    const ImageInfo header = info_of(p);
    if (info) *info = header;
    int cb = 0, ce = header.channels;
    IBR_CHECK(pick(header, cb, ce));
    is.clear();
    is.seekg(0);
    Imf::InputFile file(is, exr_threads());
    const Imath::Box2i dw = file.header().dataWindow();
    if (dw != p.header.dataWindow()) return fail(unreadable(path, "inconsistent header"));
    Image img(p.width, p.height, ce - cb);
    const std::size_t xs = sizeof(float) * (ce - cb), ys = xs * p.width;
    Imf::FrameBuffer fb;
    for (int k = cb; k < ce; ++k) {
      fb.insert(p.order[k], Imf::Slice::Make(Imf::FLOAT, img.pixels.data() + (k - cb), dw, xs, ys));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return img;
  } catch (const std::exception& e) {
    return fail(unreadable(path, e.what()));
  } catch (...) {
    return fail(unreadable(path, "unknown OpenEXR error"));
  }
}

Result<std::string> encode_exr(const Image& image, const std::vector<std::string>& names,
                               const std::map<std::string, std::vector<double>>& attributes) {
  try {
    const int nc = image.channels;
    std::vector<std::string> ch;
    for (int c = 0; c < nc; ++c) {
      ch.push_back(c < static_cast<int>(names.size()) ? names[c] : default_channel_name(c, nc));
    }
    std::set<std::string> seen;
    for (const auto& n : ch) {
      if (n.empty()) return fail("empty channel name");
      if (!seen.insert(n).second) return fail("duplicate channel name '" + n + "'");
    }
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const auto& n : ch) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
    for (const auto& [name, v] : attributes) {
      if (v.empty()) continue;
      if (v.size() == 1) {
        header.insert(name, Imf::DoubleAttribute(v[0]));
      } else if (v.size() == 2) {
        header.insert(name, Imf::V2dAttribute(Imath::V2d(v[0], v[1])));
      } else if (v.size() == 3) {
        header.insert(name, Imf::V3dAttribute(Imath::V3d(v[0], v[1], v[2])));
      } else if (v.size() == 9) {
        header.insert(name, Imf::M33dAttribute(
                                Imath::M33d(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8])));
      } else if (v.size() == 16) {
        header.insert(name, Imf::M44dAttribute(Imath::M44d(v[0], v[1], v[2], v[3], v[4], v[5], v[6],
                                                           v[7], v[8], v[9], v[10], v[11], v[12],
                                                           v[13], v[14], v[15])));
      } else {
        header.insert(name, Imf::FloatVectorAttribute(std::vector<float>(v.begin(), v.end())));
      }
    }
    MemoryOStream os;
    {
      Imf::OutputFile out(os, header, exr_threads());
      const std::size_t xs = sizeof(float) * nc, ys = xs * image.width;
      Imf::FrameBuffer fb;
      // OpenEXR only reads through the slices' pointers when writing.
      char* base = const_cast<char*>(reinterpret_cast<const char*>(image.pixels.data()));
      for (int c = 0; c < nc; ++c) {
        fb.insert(ch[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys));
      }
      out.setFrameBuffer(fb);
      out.writePixels(image.height);
    }  // the destructor writes the line offset table
    return os.take();
  } catch (const std::exception& e) {
    return fail(one_line(e.what()));
  } catch (...) {
    return fail("unknown OpenEXR error");
  }
}

}  // namespace ibr::detail

namespace ibr {

void set_exr_threads(int n) {
  detail::g_exr_threads = std::max(n, 0);
}

}  // namespace ibr
