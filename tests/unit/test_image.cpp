// Image files: sRGB on integer formats, exact float EXR, header attributes, atomic writes.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/image.hpp"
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

}  // namespace
}  // namespace ibr
