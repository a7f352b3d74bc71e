// Image files: sRGB on integer formats, exact float EXR, header attributes, atomic writes;
// the direct PNG and EXR codecs against OpenImageIO (the ibr_oiio plugin) on every kind of
// file, bit for bit; damaged files; other formats through the plugin, and without it.
#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <OpenEXR/ImfVecAttribute.h>
#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <mutex>
#include <set>
#include <thread>

#include "core/exr_io.hpp"
#include "core/image.hpp"
#include "core/image_plugin.hpp"
#include "core/image_pool.hpp"
#include "core/thread_pool.hpp"
#include "support/scratch.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  static const fs::path d = testdata::scratch("image");
  return d / name;
}

TEST(Image, PngIsSrgbEncodedAndDecoded) {
  Image img(3, 1, 3);
  for (int c = 0; c < 3; ++c)
    img.at(0, 0, c) = 0.f, img.at(1, 0, c) = 0.2158605f, img.at(2, 0, c) = 1.f;
  ASSERT_TRUE(write_image(scratch("s.png"), img));
  auto raw = read_image_raw(scratch("s.png"));
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->at(1, 0, 0), 128.f);  // linear 0.21586 is sRGB 128/255
  auto lin = read_color_image(scratch("s.png"));
  ASSERT_TRUE(lin);
  EXPECT_NEAR(lin->at(1, 0, 1), 0.2158605f, 1e-6);  // sRGB 128/255 decoded
  EXPECT_EQ(lin->at(2, 0, 2), 1.f);
}

TEST(Image, ExrIsExactFloatAndCarriesDoubleAttributes) {
  Image img(4, 2, 1);
  for (std::size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = 1.0f / (k + 3) + 1e4f * k;
  WriteOptions opt;
  opt.channel_names = {"Z"};
  opt.double_attributes = {{"ibr:eyep", {0.1, 1e5 + 1e-9, -3}},
                           {"ibr:P", {1, 2, 3, 4, 5, 6, 7, 8, 9.000000001}}};
  ASSERT_TRUE(write_image(scratch("d.exr"), img, opt));
  auto back = read_image_raw(scratch("d.exr"));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pixels, img.pixels);
  auto info = read_image_info(scratch("d.exr"));
  ASSERT_TRUE(info);
  EXPECT_EQ(info->channel_names, std::vector<std::string>{"Z"});
  EXPECT_EQ(info->numeric_attributes["ibr:eyep"], (std::vector<double>{0.1, 1e5 + 1e-9, -3}));
  EXPECT_EQ(info->numeric_attributes["ibr:P"][8], 9.000000001);
}

TEST(Image, GrayPngReadsIntegerValuesAndExpandsToRgb) {
  Image img(2, 1, 1);
  img.at(0, 0) = 0.f;
  img.at(1, 0) = 1.f;
  ASSERT_TRUE(write_image(scratch("g.png"), img));
  auto raw = read_image_raw(scratch("g.png"));
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->at(1, 0), 255.f);
  auto rgb = read_color_image(scratch("g.png"));
  ASSERT_TRUE(rgb);
  EXPECT_EQ(rgb->channels, 3);
}

TEST(Image, FailedWriteLeavesTargetAndNoTemporary) {
  Image img(2, 2, 3, 0.5f);
  ASSERT_TRUE(write_image(scratch("keep.png"), img));
  auto before = fs::file_size(scratch("keep.png"));
  EXPECT_FALSE(write_image(scratch("keep.tga"), img));  // unsupported extension
  EXPECT_FALSE(write_image(scratch("no/such/dir/x.png"), img));
  EXPECT_EQ(fs::file_size(scratch("keep.png")), before);
  for (const auto& e : fs::directory_iterator(scratch("").parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

// A header that asks for more than --max-image-mb is refused before its pixels are read.
TEST(Image, HeadersOverTheSizeLimitAreRefused) {
  Image img(1024, 512, 4, 0.5f);  // 8 MB decoded
  ASSERT_TRUE(write_image(scratch("big.exr"), img));
  set_max_image_mb(7);
  auto r = read_image_raw(scratch("big.exr"));
  set_max_image_mb(kDefaultMaxImageMB);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("big.exr: a 1024x512x4 image needs 8 MB decoded, over the "
                                   "limit of 7 MB (raise it with --max-image-mb)"),
            std::string::npos)
      << r.error().message;
  set_max_image_mb(8);
  EXPECT_TRUE(read_image_raw(scratch("big.exr")));
  set_max_image_mb(kDefaultMaxImageMB);
}

TEST(Image, UnreadableAndMissingFilesAreNamed) {
  auto missing = read_image_info("scratch/nope.png");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().message, "scratch/nope.png: no such file");
  // A folder or a device is refused before any codec sees it (the list fuzzer found that
  // OpenImageIO, asked to open "/", kept memory on every try).
  auto folder = read_image_info("/");
  ASSERT_FALSE(folder);
  EXPECT_EQ(folder.error().message, "/: is a folder, not an image");
  auto device = read_color_image("/dev/null");
  ASSERT_FALSE(device);
  EXPECT_EQ(device.error().message, "/dev/null: is not a regular file");
  {
    std::FILE* f = std::fopen(scratch("text.png").c_str(), "w");
    std::fputs("not an image", f);
    std::fclose(f);
  }
  auto bad = read_image_info(scratch("text.png"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("unreadable image"), std::string::npos);
  EXPECT_EQ(bad.error().message.find('\n'), std::string::npos);
}

// ---- Fixtures written with libpng and OpenEXR directly ------------------------------------

struct PngKind {
  std::string name;
  int color_type, bit_depth;
  bool trns = false, interlace = false;
  double gama = 0;    // file gamma of a gAMA chunk (0: none)
  bool srgb = false;  // an sRGB chunk
};

// A 13x7 PNG of that kind with varied values (alpha 0, 255 and between among them).
void write_png_fixture(const fs::path& path, const PngKind& k) {
  const int w = 13, h = 7;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_TRUE(f);
  png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(p);
  png_init_io(p, f);
  png_set_IHDR(p, info, w, h, k.bit_depth, k.color_type,
               k.interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  int channels = 1;
  if (k.color_type == PNG_COLOR_TYPE_GRAY_ALPHA) channels = 2;
  if (k.color_type == PNG_COLOR_TYPE_RGB) channels = 3;
  if (k.color_type == PNG_COLOR_TYPE_RGB_ALPHA) channels = 4;
  if (k.color_type == PNG_COLOR_TYPE_PALETTE) {
    std::vector<png_color> pal(1 << k.bit_depth);
    for (std::size_t i = 0; i < pal.size(); ++i)
      pal[i] = {png_byte(i * 16), png_byte(255 - i * 10), png_byte(i * 3)};
    png_set_PLTE(p, info, pal.data(), int(pal.size()));
    if (k.trns) {
      png_byte t[3] = {0, 128, 255};
      png_set_tRNS(p, info, t, 3, nullptr);
    }
  } else if (k.trns) {
    png_color_16 c{};
    c.gray = c.red = c.green = c.blue = 36;
    png_set_tRNS(p, info, nullptr, 0, &c);
  }
  if (k.gama > 0) png_set_gAMA(p, info, k.gama);
  if (k.srgb) png_set_sRGB(p, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(p, info);
  const int rowbytes = (w * channels * k.bit_depth + 7) / 8;
  std::vector<std::vector<png_byte>> rows(h, std::vector<png_byte>(rowbytes));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < rowbytes; ++x) {
      int v = (y * 37 + x * 11 + 3) & 0xff;
      if (k.color_type == PNG_COLOR_TYPE_PALETTE && k.bit_depth == 8) v %= 16;
      if ((x + y) % 9 == 0) v = 0;
      if ((x + 2 * y) % 7 == 0) v = 255;
      rows[y][x] = png_byte(v);
    }
  }
  std::vector<png_bytep> rp;
  for (auto& r : rows) rp.push_back(r.data());
  png_write_image(p, rp.data());
  png_write_end(p, info);
  png_destroy_write_struct(&p, &info);
  std::fclose(f);
}

struct ExrChannel {
  std::string name;
  Imf::PixelType type;
};

// A 21x9 scanline (or tiled) ZIP EXR whose data window starts at `origin`.
void write_exr_fixture(const fs::path& path, const std::vector<ExrChannel>& channels,
                       bool tiled = false, Imath::V2i origin = {0, 0}) {
  const int w = 21, h = 9;
  Imath::Box2i dw(origin, origin + Imath::V2i(w - 1, h - 1));
  Imf::Header header(Imath::Box2i({0, 0}, {w - 1, h - 1}), dw);
  header.insert("ibr:eyep", Imf::V3dAttribute(Imath::V3d(0.1, 1e5 + 1e-9, -3)));
  header.insert("ibr:P", Imf::M33dAttribute(Imath::M33d(1, 2, 3, 4, 5, 6, 7, 8, 9.000000001)));
  std::vector<std::vector<char>> store;
  Imf::FrameBuffer fb;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    header.channels().insert(channels[c].name, Imf::Channel(channels[c].type));
    store.emplace_back(std::size_t(w) * h * 4);
    char* data = store.back().data();
    for (int k = 0; k < w * h; ++k) {
      float v = std::sin(float(k * 7 + c * 13)) * 1000.f / float(k % 5 + 1);
      if (k == 3) v = INFINITY;
      if (channels[c].type == Imf::HALF) reinterpret_cast<half*>(data)[k] = half(v);
      if (channels[c].type == Imf::FLOAT) reinterpret_cast<float*>(data)[k] = v;
      if (channels[c].type == Imf::UINT) reinterpret_cast<unsigned*>(data)[k] = unsigned(k * 977);
    }
    std::size_t size = channels[c].type == Imf::HALF ? 2 : 4;
    fb.insert(channels[c].name, Imf::Slice::Make(channels[c].type, data, dw, size, size * w));
  }
  if (tiled) {
    header.setTileDescription(Imf::TileDescription(8, 4));
    Imf::TiledOutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
  } else {
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(h);
  }
}

bool same_bits(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// The direct reader and OpenImageIO agree on the header and on every pixel, bit for bit.
void expect_same_as_openimageio(const fs::path& path) {
  SCOPED_TRACE(path.filename().string());
  auto info = read_image_info(path);
  auto oinfo = detail::plugin_read_info(path);
  ASSERT_TRUE(info) << info.error().message;
  ASSERT_TRUE(oinfo) << oinfo.error().message;
  EXPECT_EQ(info->channel_names, oinfo->channel_names);
  EXPECT_EQ(info->width, oinfo->width);
  EXPECT_EQ(info->height, oinfo->height);
  EXPECT_EQ(info->channels, oinfo->channels);
  EXPECT_EQ(info->integer_max, oinfo->integer_max);
  EXPECT_EQ(info->is_float, oinfo->is_float);
  EXPECT_EQ(info->format, oinfo->format);
  if (info->format == "openexr") {
    EXPECT_EQ(info->numeric_attributes, oinfo->numeric_attributes);
  } else {  // PNG: none (OpenImageIO's oiio:Gamma, XResolution ... are not read)
    EXPECT_TRUE(info->numeric_attributes.empty());
  }
  auto raw = read_image_raw(path), oraw = detail::plugin_read_raw(path);
  ASSERT_TRUE(raw && oraw);
  EXPECT_TRUE(same_bits(*raw, *oraw)) << "read_image_raw";
  for (int c = 0; c < info->channels; ++c) {
    auto one = read_image_raw(path, c), oone = detail::plugin_read_raw(path, c);
    ASSERT_TRUE(one && oone);
    EXPECT_TRUE(same_bits(*one, *oone)) << "channel " << c;
  }
  auto color = read_color_image(path), ocolor = detail::plugin_read_color(path);
  ASSERT_TRUE(color && ocolor);
  EXPECT_TRUE(same_bits(*color, *ocolor)) << "read_color_image";
}

TEST(ImageCodecs, PngReadsAsOpenImageIODid) {
  const std::vector<PngKind> kinds = {
      {"gray8", PNG_COLOR_TYPE_GRAY, 8},
      {"gray_alpha8", PNG_COLOR_TYPE_GRAY_ALPHA, 8},
      {"rgb8", PNG_COLOR_TYPE_RGB, 8},
      {"rgba8", PNG_COLOR_TYPE_RGB_ALPHA, 8},
      {"gray16", PNG_COLOR_TYPE_GRAY, 16},
      {"gray_alpha16", PNG_COLOR_TYPE_GRAY_ALPHA, 16},
      {"rgb16", PNG_COLOR_TYPE_RGB, 16},
      {"rgba16", PNG_COLOR_TYPE_RGB_ALPHA, 16},
      {"palette8", PNG_COLOR_TYPE_PALETTE, 8},
      {"palette4_trns", PNG_COLOR_TYPE_PALETTE, 4, true},
      {"palette1", PNG_COLOR_TYPE_PALETTE, 1},
      {"gray1", PNG_COLOR_TYPE_GRAY, 1},
      {"gray2", PNG_COLOR_TYPE_GRAY, 2},
      {"gray4", PNG_COLOR_TYPE_GRAY, 4},
      {"gray8_trns", PNG_COLOR_TYPE_GRAY, 8, true},
      {"rgb8_trns", PNG_COLOR_TYPE_RGB, 8, true},
      {"rgb8_interlaced", PNG_COLOR_TYPE_RGB, 8, false, true},
      {"rgba8_interlaced", PNG_COLOR_TYPE_RGB_ALPHA, 8, false, true},
      {"rgba8_gamma22", PNG_COLOR_TYPE_RGB_ALPHA, 8, false, false, 1 / 2.2},
      {"rgba16_gamma1", PNG_COLOR_TYPE_RGB_ALPHA, 16, false, false, 1.0},
      {"gray_alpha8_srgb", PNG_COLOR_TYPE_GRAY_ALPHA, 8, false, false, 0, true},
  };
  for (const auto& k : kinds) {
    fs::path path = scratch(k.name + ".png");
    write_png_fixture(path, k);
    expect_same_as_openimageio(path);
  }
}

TEST(ImageCodecs, ExrReadsAsOpenImageIODid) {
  using C = std::vector<ExrChannel>;
  const std::vector<std::pair<std::string, C>> kinds = {
      {"z_float", {{"Z", Imf::FLOAT}}},
      {"rgb_half", {{"R", Imf::HALF}, {"G", Imf::HALF}, {"B", Imf::HALF}}},
      {"junk_depth", {{"A.junk", Imf::FLOAT}, {"depth.Z", Imf::FLOAT}}},
      {"render",
       {{"R", Imf::FLOAT},
        {"G", Imf::FLOAT},
        {"B", Imf::FLOAT},
        {"A", Imf::FLOAT},
        {"Z", Imf::FLOAT},
        {"component", Imf::FLOAT},
        {"object", Imf::FLOAT}}},
      {"mixed",
       {{"R", Imf::HALF},
        {"G", Imf::HALF},
        {"B", Imf::HALF},
        {"Y", Imf::FLOAT},
        {"alpha", Imf::HALF},
        {"Depth", Imf::FLOAT},
        {"depth", Imf::FLOAT},
        {"Zback", Imf::FLOAT},
        {"real", Imf::FLOAT},
        {"RA", Imf::HALF}}},
      {"layers",
       {{"N.X", Imf::FLOAT},
        {"N.Y", Imf::FLOAT},
        {"N.Z", Imf::FLOAT},
        {"P.x", Imf::HALF},
        {"P.z", Imf::HALF},
        {"b.R", Imf::FLOAT},
        {"a.b.Z", Imf::FLOAT},
        {"a.b.A", Imf::FLOAT},
        {"X", Imf::FLOAT},
        {"Y", Imf::FLOAT},
        {"r", Imf::FLOAT},
        {"g", Imf::FLOAT}}},
      {"xz", {{"X", Imf::FLOAT}, {"Z", Imf::FLOAT}, {"W", Imf::FLOAT}}},
  };
  for (const auto& [name, channels] : kinds) {
    fs::path path = scratch(name + ".exr");
    write_exr_fixture(path, channels);
    expect_same_as_openimageio(path);
  }
  write_exr_fixture(scratch("tiled.exr"), {{"R", Imf::HALF}, {"Z", Imf::FLOAT}}, true);
  expect_same_as_openimageio(scratch("tiled.exr"));
  write_exr_fixture(scratch("window.exr"), {{"Z", Imf::FLOAT}}, false, {-5, 3});
  expect_same_as_openimageio(scratch("window.exr"));
}

// What ibr itself writes reads the same both ways too.
TEST(ImageCodecs, IbrOutputsReadAsOpenImageIODid) {
  for (int c = 1; c <= 4; ++c) {
    Image img(9, 5, c);
    for (std::size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = float(k % 17) / 16.f;
    fs::path png = scratch("ibr" + std::to_string(c) + ".png");
    ASSERT_TRUE(write_image(png, img));
    expect_same_as_openimageio(png);
    WriteOptions o16;
    o16.png_bits = 16;
    fs::path png16 = scratch("ibr16_" + std::to_string(c) + ".png");
    ASSERT_TRUE(write_image(png16, img, o16));
    expect_same_as_openimageio(png16);
    fs::path exr = scratch("ibr" + std::to_string(c) + ".exr");
    ASSERT_TRUE(write_image(exr, img));
    expect_same_as_openimageio(exr);
  }
}

TEST(ImageCodecs, ExrChannelOrderIsOpenImageIOs) {
  EXPECT_EQ(detail::exr_channel_order({"A", "B", "G", "R", "Z", "component"}),
            (std::vector<std::string>{"R", "G", "B", "A", "Z", "component"}));
  EXPECT_EQ(detail::exr_channel_order({"A.junk", "depth.Z"}),
            (std::vector<std::string>{"A.junk", "depth.Z"}));
  EXPECT_EQ(detail::exr_channel_order({"X", "Y", "Z"}), (std::vector<std::string>{"X", "Y", "Z"}));
  EXPECT_EQ(detail::exr_channel_order({"A", "Y"}), (std::vector<std::string>{"Y", "A"}));
}

TEST(ImageCodecs, PngRoundTripsEveryChannelCount) {
  for (int c = 1; c <= 4; ++c) {
    Image img(6, 3, c);
    for (std::size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = float(k % 7) / 6.f;
    if (c == 2 || c == 4) {
      for (std::size_t k = c - 1; k < img.pixels.size(); k += c) img.pixels[k] = 1.f;
    }
    ASSERT_TRUE(write_image(scratch("rt.png"), img));
    auto info = read_image_info(scratch("rt.png"));
    ASSERT_TRUE(info);
    EXPECT_EQ(info->channels, c);
    EXPECT_EQ(info->integer_max, 255.0);
    EXPECT_EQ(info->format, "png");
    auto raw = read_image_raw(scratch("rt.png"));
    ASSERT_TRUE(raw);
    for (std::size_t k = 0; k < img.pixels.size(); ++k) {
      bool alpha = (c == 2 || c == 4) && int(k % c) == c - 1;
      float want = alpha ? img.pixels[k] : linear_to_srgb(img.pixels[k]);
      EXPECT_EQ(raw->pixels[k], std::round(want * 255.f)) << c << " " << k;
    }
    auto color = read_color_image(scratch("rt.png"));
    ASSERT_TRUE(color);
    EXPECT_EQ(color->channels, 3);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(color->at(i, 1, 0), img.at(i, 1, 0), 0.01f);
      if (c >= 3) {
        EXPECT_NEAR(color->at(i, 1, 2), img.at(i, 1, 2), 0.01f);
      }
    }
  }
}

// The 8-bit encoder's table gives the byte lround(linear_to_srgb(v) * 255) would (checked on
// every float of [0,1] once; here on a dense sample, the code boundaries and odd values).
TEST(ImageCodecs, Png8SrgbEncodingIsExact) {
  std::vector<float> values = {0.f, -1.f, 2.f, INFINITY, -INFINITY, 1e-30f, 1.f};
  for (int k = 0; k <= 200000; ++k) values.push_back(float(k) / 200000.f);
  for (int k = 0; k <= 255; ++k) {  // around each code's linear boundary
    float b = srgb_to_linear((k + 0.5f) / 255.f);
    values.push_back(b);
    values.push_back(std::nextafter(b, 0.f));
    values.push_back(std::nextafter(b, 1.f));
  }
  Image img(int(values.size()), 1, 1);
  img.pixels.assign(values.begin(), values.end());
  ASSERT_TRUE(write_image(scratch("exact.png"), img));
  auto raw = read_image_raw(scratch("exact.png"));
  ASSERT_TRUE(raw);
  for (std::size_t k = 0; k < values.size(); ++k) {
    ASSERT_EQ(raw->pixels[k], float(std::lround(linear_to_srgb(values[k]) * 255.f))) << values[k];
  }
}

// 8-bit color with alpha, 2 and 4 channels: alpha stored linearly, color sRGB-encoded and then
// divided by the stored alpha as OpenImageIO 2.4 writes it (c * 255 / a, integer, clamped;
// alpha 0 and 255 leave it), out-of-range and infinite values clamped; read back raw, color is
// multiplied by alpha again (c * a / 255, integer: read_png).
TEST(ImageCodecs, Png8StoresColorOverAlphaAsOpenImageIO) {
  const float values[] = {0.f, 0.003f, 0.2f, 0.5f, 0.9f, 1.f, 1.5f, -0.2f, INFINITY};
  const float alphas[] = {0.f, 1.f / 255, 0.1f, 0.5f, 0.73f, 0.999f, 1.f, 2.f, -1.f};
  for (int c : {2, 4}) {
    Image img(9, 9, c);
    for (int j = 0; j < 9; ++j) {
      for (int i = 0; i < 9; ++i) {
        for (int k = 0; k + 1 < c; ++k) img.at(i, j, k) = values[(i + 2 * k) % 9];
        img.at(i, j, c - 1) = alphas[j];
      }
    }
    ASSERT_TRUE(write_image(scratch("ca.png"), img));
    auto raw = read_image_raw(scratch("ca.png"));
    ASSERT_TRUE(raw);
    for (int j = 0; j < 9; ++j) {
      for (int i = 0; i < 9; ++i) {
        const long a = std::lround(std::clamp(alphas[j], 0.f, 1.f) * 255.f);
        const std::size_t p = (std::size_t(j) * 9 + i) * c;
        EXPECT_EQ(raw->pixels[p + c - 1], float(a)) << c << " " << i << "," << j;
        for (int k = 0; k + 1 < c; ++k) {
          long v = std::lround(linear_to_srgb(img.at(i, j, k)) * 255.f);
          if (a != 0 && a != 255) v = std::min(255L, v * 255 / a);
          v = v * a / 255;
          EXPECT_EQ(raw->pixels[p + k], float(v)) << c << " " << i << "," << j << " " << k;
        }
      }
    }
  }
}

TEST(ImageCodecs, Png16StoresOneChannelLinearlyAndColorAsSrgb) {
  Image depth(5, 2, 1);
  for (std::size_t k = 0; k < depth.pixels.size(); ++k)
    depth.pixels[k] = float(k * 6007 + 1) / 65535.f;
  WriteOptions opt;
  opt.png_bits = 16;
  ASSERT_TRUE(write_image(scratch("d16.png"), depth, opt));
  auto raw = read_image_raw(scratch("d16.png"));
  ASSERT_TRUE(raw);
  auto info = read_image_info(scratch("d16.png"));
  ASSERT_TRUE(info);
  EXPECT_EQ(info->integer_max, 65535.0);
  for (std::size_t k = 0; k < depth.pixels.size(); ++k) EXPECT_EQ(raw->pixels[k], k * 6007 + 1);
  Image rgb(2, 1, 3, 0.2158605f);
  ASSERT_TRUE(write_image(scratch("c16.png"), rgb, opt));
  auto back = read_color_image(scratch("c16.png"));
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->pixels[0], 0.2158605f, 1e-5f);
  opt.png_bits = 12;
  EXPECT_FALSE(write_image(scratch("c12.png"), rgb, opt));
  EXPECT_FALSE(write_image(scratch("c5.png"), Image(2, 2, 5)));  // PNG has 1 to 4 channels
}

TEST(ImageCodecs, ExrRoundTripsNamesAttributesAndIsDeterministic) {
  Image img(7, 3, 5);
  for (std::size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = float(k) * 0.37f - 4.f;
  WriteOptions opt;
  opt.channel_names = {"R", "G", "B", "A", "Z"};
  opt.double_attributes = {{"one", {0.5}},
                           {"two", {1, 2}},
                           {"ibr:eyep", {0.1, 0.2, 0.3}},
                           {"ibr:P", {1, 2, 3, 4, 5, 6, 7, 8, 9}},
                           {"m44", std::vector<double>(16, 2.0)},
                           {"five", {1, 2, 3, 4, 5}}};
  ASSERT_TRUE(write_image(scratch("a.exr"), img, opt));
  ASSERT_TRUE(write_image(scratch("b.exr"), img, opt));
  auto bytes = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  EXPECT_EQ(bytes(scratch("a.exr")), bytes(scratch("b.exr")));
  auto info = read_image_info(scratch("a.exr"));
  ASSERT_TRUE(info);
  EXPECT_EQ(info->channel_names, opt.channel_names);
  EXPECT_EQ(info->format, "openexr");
  EXPECT_TRUE(info->is_float);
  for (const auto& [name, v] : opt.double_attributes) {
    EXPECT_EQ(info->numeric_attributes[name], v) << name;
  }
  auto back = read_image_raw(scratch("a.exr"));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pixels, img.pixels);
  auto z = read_image_raw(scratch("a.exr"), 4);
  ASSERT_TRUE(z);
  ASSERT_EQ(z->channels, 1);
  for (int k = 0; k < 21; ++k) EXPECT_EQ(z->pixels[k], img.pixels[k * 5 + 4]);
  auto none = read_image_raw(scratch("a.exr"), 5);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("a.exr: has no channel 5"), std::string::npos);
  opt.channel_names = {"R", "R"};
  EXPECT_FALSE(write_image(scratch("dup.exr"), Image(2, 2, 2), opt));
}

TEST(ImageCodecs, UintExrChannelsReadAsTheirValues) {
  write_exr_fixture(scratch("id.exr"), {{"id", Imf::UINT}, {"Z", Imf::FLOAT}});
  auto info = read_image_info(scratch("id.exr"));
  ASSERT_TRUE(info);
  EXPECT_EQ(info->channel_names, (std::vector<std::string>{"Z", "id"}));
  auto id = read_image_raw(scratch("id.exr"), 1);
  ASSERT_TRUE(id);
  EXPECT_EQ(id->pixels[5], 5.f * 977);
}

fs::path truncated_copy(const fs::path& from, const std::string& name, double keep) {
  std::ifstream in(from, std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  fs::path to = scratch(name);
  std::ofstream(to, std::ios::binary) << all.substr(0, std::size_t(all.size() * keep));
  return to;
}

TEST(ImageCodecs, DamagedFilesAreOneLineErrorsAndLibpngIsSilent) {
  Image img(64, 64, 3);
  for (std::size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = float(k % 251) / 250.f;
  ASSERT_TRUE(write_image(scratch("whole.png"), img));
  ASSERT_TRUE(write_image(scratch("whole.exr"), img));
  testing::internal::CaptureStderr();
  auto png = read_image_raw(truncated_copy(scratch("whole.png"), "cut.png", 0.5));
  auto exr = read_image_raw(truncated_copy(scratch("whole.exr"), "cut.exr", 0.5));
  auto exr_header = read_image_info(truncated_copy(scratch("whole.exr"), "cut_header.exr", 0.01));
  std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "");
  ASSERT_FALSE(png);
  EXPECT_NE(png.error().message.find("cut.png: unreadable image: "), std::string::npos)
      << png.error().message;
  ASSERT_FALSE(exr);
  EXPECT_NE(exr.error().message.find("cut.exr: unreadable image: "), std::string::npos);
  EXPECT_NE(exr.error().message.find("Unexpected end of file"), std::string::npos)
      << exr.error().message;
  ASSERT_FALSE(exr_header);
  EXPECT_NE(exr_header.error().message.find("cut_header.exr: unreadable image: "),
            std::string::npos);
  for (const auto* e : {&png.error(), &exr.error(), &exr_header.error()}) {
    EXPECT_EQ(e->message.find('\n'), std::string::npos) << e->message;
  }
  // Not PNG or EXR by their first bytes, whatever the name: OpenImageIO's turn, and its error.
  std::ofstream(scratch("bad_magic.exr"), std::ios::binary) << "v/1\x02 not really an EXR file";
  auto bad = read_image_info(scratch("bad_magic.exr"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("bad_magic.exr: unreadable image: "), std::string::npos)
      << bad.error().message;
}

// Sets the big-endian 32-bit value at `at` and recomputes the chunk's CRC (IHDR: bytes 12..29).
void patch_png_ihdr(const fs::path& path, std::uint32_t width, std::uint32_t height) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  unsigned char ihdr[17];  // "IHDR" + 13 bytes of data
  f.seekg(12);
  f.read(reinterpret_cast<char*>(ihdr), 17);
  for (int i = 0; i < 4; ++i) {
    ihdr[4 + i] = (width >> (24 - 8 * i)) & 0xff;
    ihdr[8 + i] = (height >> (24 - 8 * i)) & 0xff;
  }
  std::uint32_t crc = static_cast<std::uint32_t>(crc32(0, ihdr, 17));
  unsigned char c[4] = {static_cast<unsigned char>(crc >> 24),
                        static_cast<unsigned char>(crc >> 16), static_cast<unsigned char>(crc >> 8),
                        static_cast<unsigned char>(crc)};
  f.seekp(12);
  f.write(reinterpret_cast<char*>(ihdr), 17);
  f.write(reinterpret_cast<char*>(c), 4);
}

TEST(ImageCodecs, PngHeaderOverTheLimitIsRefusedBeforeDecoding) {
  ASSERT_TRUE(write_image(scratch("huge.png"), Image(4, 4, 4, 0.5f)));
  patch_png_ihdr(scratch("huge.png"), 900000, 900000);  // libpng's own limit is 1000000
  auto r = read_image_raw(scratch("huge.png"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("huge.png: image of 900000x900000 pixels exceeds the limit"),
            std::string::npos)
      << r.error().message;
  patch_png_ihdr(scratch("huge.png"), 4096, 2048);  // 128 MB decoded
  set_max_image_mb(100);
  auto mb = read_image_info(scratch("huge.png"));
  set_max_image_mb(kDefaultMaxImageMB);
  ASSERT_FALSE(mb);
  EXPECT_NE(mb.error().message.find("huge.png: a 4096x2048x4 image needs 128 MB decoded, over "
                                    "the limit of 100 MB (raise it with --max-image-mb)"),
            std::string::npos)
      << mb.error().message;
}

TEST(ImageCodecs, OtherFormatsReadThroughTheOpenImageIOPlugin) {
  Image img(16, 8, 3);
  for (std::size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = float(k % 3) * 0.5f;
  ASSERT_TRUE(detail::plugin_write(scratch("x.jpg"), img, 8));
  ASSERT_TRUE(detail::plugin_write(scratch("x.tif"), img, 16));
  auto jpeg = read_image_info(scratch("x.jpg"));
  ASSERT_TRUE(jpeg) << jpeg.error().message;
  EXPECT_EQ(jpeg->format, "jpeg");
  EXPECT_EQ(jpeg->channels, 3);
  EXPECT_EQ(jpeg->integer_max, 255.0);
  auto color = read_color_image(scratch("x.jpg"));
  ASSERT_TRUE(color);
  EXPECT_EQ(color->width, 16);
  auto tiff = read_image_raw(scratch("x.tif"), 1);
  ASSERT_TRUE(tiff) << tiff.error().message;
  EXPECT_EQ(tiff->pixels[0], std::round(0.5f * 65535.f));
}

// A process of its own (the plugin is loaded once per process): set_oiio_plugin_path names a
// missing file, and a file that is neither PNG nor EXR gets the clear error.
TEST(ImageCodecsDeathTest, MissingPluginIsAClearError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        set_oiio_plugin_path("/nonexistent/ibr_oiio.so");
        std::ofstream(scratch("y.jpg")) << "not a jpeg";
        auto r = read_image_info(scratch("y.jpg"));
        std::fprintf(stderr, "%s\n", r ? "read" : r.error().message.c_str());
        auto png = write_image(scratch("ok.png"), Image(2, 2, 3));
        std::exit(!r && png && read_image_raw(scratch("ok.png")) ? 0 : 1);
      },
      testing::ExitedWithCode(0),
      "y\\.jpg: unreadable image: not PNG or EXR, and the OpenImageIO plugin could not be "
      "loaded \\(/nonexistent/ibr_oiio\\.so: cannot open shared object file");
}

TEST(ImageCodecs, TwoThreadsReadDifferentFilesAtOnce) {
  Image img(256, 128, 4);
  for (std::size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = float(k % 509) / 508.f;
  ASSERT_TRUE(write_image(scratch("t.png"), img));
  ASSERT_TRUE(write_image(scratch("t.exr"), img));
  auto want_png = read_image_raw(scratch("t.png"));
  auto want_exr = read_image_raw(scratch("t.exr"));
  ASSERT_TRUE(want_png && want_exr);
  bool png_same = true, exr_same = true;
  std::thread a([&] {
    for (int i = 0; i < 20; ++i) {
      auto r = read_image_raw(scratch("t.png"));
      png_same = png_same && r && same_bits(*r, *want_png);
    }
  });
  std::thread b([&] {
    for (int i = 0; i < 20; ++i) {
      auto r = read_image_raw(scratch("t.exr"));
      exr_same = exr_same && r && same_bits(*r, *want_exr);
    }
  });
  a.join();
  b.join();
  EXPECT_TRUE(png_same);
  EXPECT_TRUE(exr_same);
}

// core/big_buffer.hpp: a block of 1 MiB or more is a mapping of its own starting on a 2 MiB
// boundary, writable end to end, and freed with its length (a wrong length would unmap a
// neighbour or leak: the loop allocates and frees 64 of them); smaller blocks come from
// operator new with its alignment; a vector grown across the threshold keeps its values.
TEST(BigBuffer, BigBlocksAreHugePageAlignedMappingsSmallOnesComeFromNew) {
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  for (int round = 0; round < 64; ++round) {
    for (std::size_t n : {std::size_t(1) << 20, (std::size_t(12) << 20) + 3}) {
      BigVector<unsigned char> big(n, 0x5a);
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % kHuge, 0u) << n;
      EXPECT_EQ(big.front(), 0x5a);
      EXPECT_EQ(big.back(), 0x5a);
    }
  }
  for (std::size_t n : {std::size_t(1), std::size_t(24), (std::size_t(1) << 20) - 1}) {
    BigVector<unsigned char> small(n, 1);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small.data()) % __STDCPP_DEFAULT_NEW_ALIGNMENT__,
              0u);
  }
  BigVector<std::uint32_t> grown;
  for (std::uint32_t k = 0; k < (1u << 19); ++k) grown.push_back(k);
  for (std::uint32_t k = 0; k < (1u << 19); k += 4099) ASSERT_EQ(grown[k], k);
}

// The pool (core/thread_pool.hpp): every task runs once, whatever the size; jobs nested in
// tasks finish; and a thread waiting for its nested job never takes another task of the job
// it is inside (one that takes a lock its task holds, as MeshCache's entries do: it would
// deadlock, and ctest's timeout would fail the test).
TEST(ThreadPool, RunsEveryTaskOnceAndNestsWithoutDeadlock) {
  for (int size : {1, 2, 3, 8}) {
    ThreadPool pool(size);
    EXPECT_EQ(pool.size(), size);
    std::vector<std::atomic<int>> ran(1000);
    pool.run(ran.size(), [&](std::size_t k) { ++ran[k]; });
    for (const auto& r : ran) ASSERT_EQ(r.load(), 1) << size;
    std::atomic<int> inner{0};
    std::mutex shared;  // every fourth outer task holds it across its nested job
    pool.run(16, [&](std::size_t k) {
      std::unique_lock lock(shared, std::defer_lock);
      if (k % 4 == 0) lock.lock();
      pool.run(64, [&](std::size_t) {
        ++inner;
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      });
    });
    EXPECT_EQ(inner.load(), 16 * 64) << size;
  }
}

// core/image_pool.hpp: take() hands back a given image of the asked size (its storage, not
// a copy), makes a new one for any other size, and the pool keeps at most kKeep images.
TEST(ImagePool, ReusesGivenImagesOfTheAskedSizeOnly) {
  ImagePool pool;
  Image a = pool.take(640, 480, 4);
  ASSERT_EQ(a.pixels.size(), 640u * 480 * 4);
  const float* storage = a.pixels.data();
  pool.give(std::move(a));
  EXPECT_TRUE(a.pixels.empty());
  Image other = pool.take(640, 480, 1);  // another size: new
  EXPECT_NE(other.pixels.data(), storage);
  Image again = pool.take(640, 480, 4);
  EXPECT_EQ(again.pixels.data(), storage);
  // kKeep + 2 small ones given, then the big one: the three oldest small ones are dropped.
  std::vector<const float*> given;
  for (std::size_t k = 0; k < ImagePool::kKeep + 2; ++k) {
    Image small(8, 8, 1);
    given.push_back(small.pixels.data());
    pool.give(std::move(small));
  }
  pool.give(std::move(again));
  EXPECT_EQ(pool.take(640, 480, 4).pixels.data(), storage);
  const std::set<const float*> kept(given.begin() + 3, given.end());
  std::vector<Image> taken;  // held, so no take() reuses a freed block's address
  std::size_t reused = 0;
  for (std::size_t k = 0; k < ImagePool::kKeep; ++k) {
    taken.push_back(pool.take(8, 8, 1));
    reused += kept.count(taken.back().pixels.data());
  }
  EXPECT_EQ(reused, ImagePool::kKeep - 1);
}

}  // namespace
}  // namespace ibr
