// Scene manifests: forms, depth kinds, depth_scale, depth_channel, PNG16 depth, no-data
// depth, and the refusals that need no executable.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "core/file_io.hpp"
#include "scene/depth_noise_estimate.hpp"
#include "scene/describe.hpp"
#include "scene/scene.hpp"
#include "scene/sky.hpp"
#include "support/analytic.hpp"
#include "support/scratch.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = testdata::scratch("scene");

class SceneTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kDir);
    ASSERT_TRUE(testdata::write_native_scene(kDir / "native", 4, 64, 48));
  }
  static Json manifest() {
    std::ifstream in(kDir / "native" / "scene.json");
    return Json::parse(in);
  }
  static Result<Scene> load(const Json& m, const std::string& name = "t.json") {
    fs::path p = kDir / "native" / name;
    EXPECT_TRUE(write_file_atomic(p, dump_json(m)));
    return load_scene(p);
  }
};

TEST_F(SceneTest, LoadsAllFormsAndKinds) {
  auto s = load_scene(kDir / "native" / "scene.json");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->components.size(), 4u);
  EXPECT_EQ(s->components[1].depth_kind, DepthKind::kRange);
  EXPECT_EQ(s->components[0].camera.width, 64);
  auto checks = check_scene(*s);
  ASSERT_TRUE(checks);
  for (const auto& c : *checks) {
    EXPECT_GT(c.valid_fraction, 0.5);
    EXPECT_GT(c.depth_min, 3.0);
    EXPECT_LT(c.depth_max, 20.0);
  }
}

TEST_F(SceneTest, NoDataPixelsHaveZeroDisparity) {
  auto s = load_scene(kDir / "native" / "scene.json");
  ASSERT_TRUE(s);
  auto d = load_component(s->components[0]);
  ASSERT_TRUE(d);
  std::size_t zero_depth = 0, zero_disp = 0;
  for (std::size_t k = 0; k < d->depth.pixels.size(); ++k) {
    zero_depth += d->depth.pixels[k] == 0.f;
    zero_disp += d->disparity.pixels[k] == 0.f;
  }
  EXPECT_GT(zero_depth, 0u);  // the view sees sky above the wall
  EXPECT_EQ(zero_depth, zero_disp);
  EXPECT_EQ(d->valid_pixels, d->depth.pixels.size() - zero_depth);
}

TEST_F(SceneTest, Png16DepthWithScaleAndNamedChannel) {
  auto s = load_scene(kDir / "native" / "scene.json");
  ASSERT_TRUE(s);
  auto ref = load_component(s->components[0]);
  ASSERT_TRUE(ref);
  // Millimetres in a 16-bit PNG: depth_scale 0.001 gives metres again (to 0.5 mm).
  {
    Image mm(64, 48, 1);  // 16-bit PNG data: v * 65535 stored linearly
    for (std::size_t k = 0; k < mm.pixels.size(); ++k)
      mm.pixels[k] = float(std::lround(ref->depth.pixels[k] * 1000)) / 65535.f;
    WriteOptions opt;
    opt.png_bits = 16;
    ASSERT_TRUE(write_image(kDir / "native" / "d16.png", mm, opt));
  }
  // A two-channel EXR whose depth sits in channel "depth.Z" (OpenImageIO sorts channels).
  {
    Image two(64, 48, 2);
    for (std::size_t k = 0; k < ref->depth.pixels.size(); ++k) {
      two.pixels[2 * k] = 7.f;
      two.pixels[2 * k + 1] = ref->depth.pixels[k];
    }
    WriteOptions opt;
    opt.channel_names = {"A.junk", "depth.Z"};
    ASSERT_TRUE(write_image(kDir / "native" / "two.exr", two, opt));
  }
  Json m = manifest();
  m["components"][0]["depth"] = "d16.png";
  {  // without depth_scale, millimetres would be taken as metres: refused with the fix
    auto mm = load(m);
    ASSERT_FALSE(mm);
    EXPECT_NE(mm.error().message.find("integer depth (16-bit) without \"depth_scale\""),
              std::string::npos)
        << mm.error().message;
  }
  m["components"][0]["depth_scale"] = 0.001;
  m["components"][2]["depth"] = "two.exr";
  m["components"][2]["depth_channel"] = "depth.Z";
  auto s2 = load(m);
  ASSERT_TRUE(s2) << s2.error().message;
  auto d16 = load_component(s2->components[0]);
  ASSERT_TRUE(d16);
  for (std::size_t k = 0; k < ref->depth.pixels.size(); ++k) {
    EXPECT_NEAR(d16->depth.pixels[k], ref->depth.pixels[k], 0.0005 + 1e-6);
  }
  auto named = load_component(s2->components[2]);
  ASSERT_TRUE(named);
  EXPECT_EQ(named->depth.pixels, ref->depth.pixels);

  m["components"][2]["depth_channel"] = "depth.W";
  auto bad = load(m);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("no depth channel \"depth.W\""), std::string::npos);
}

TEST_F(SceneTest, RefusalsNameTheFieldAndFile) {
  Json m = manifest();
  m["components"][1]["name"] = "ref0";
  auto dup = load(m);
  ASSERT_FALSE(dup);
  EXPECT_NE(dup.error().message.find("components[1].name: duplicate component name"),
            std::string::npos);

  m = manifest();
  m["components"][0]["color"] = "missing.png";
  auto miss = load(m);
  ASSERT_FALSE(miss);
  EXPECT_NE(
      miss.error().message.find(
          "components[0].color: " + (kDir / "native" / "missing.png").string() + ": no such file"),
      std::string::npos)
      << miss.error().message;

  m = manifest();
  m["components"][0]["depht"] = "x";
  EXPECT_NE(load(m).error().message.find("unknown field \"depht\""), std::string::npos);

  m = manifest();
  m["components"][0]["depth_kind"] = "disparity";
  EXPECT_NE(load(m).error().message.find("depth_kind: must be"), std::string::npos);

  m = manifest();
  m["components"][0]["depth_scale"] = 0;
  EXPECT_NE(load(m).error().message.find("depth_scale: must be positive"), std::string::npos);

  m = manifest();
  m["ibr_scene"] = 2;
  EXPECT_NE(load(m).error().message.find("unsupported manifest version 2"), std::string::npos);

  m = manifest();
  m["components"] = Json::array();
  EXPECT_NE(load(m).error().message.find("at least one component"), std::string::npos);

  // "\u0000" in a file name: the system would open the name cut at the NUL (fuzz finding).
  m = manifest();
  m["components"][0]["color"] = std::string("ref0.png\0.exr", 13);
  EXPECT_NE(load(m).error().message.find("components[0].color: a file name may not contain a NUL"),
            std::string::npos);

  // A color PNG given as depth: integer data without depth_scale is refused on load (likely
  // millimetres); with one, its differing channels are refused when the pixels are read.
  m = manifest();
  m["components"][1]["depth"] = "ref0.png";
  auto integer = load(m);
  ASSERT_FALSE(integer);
  EXPECT_NE(integer.error().message.find(
                "components[1].depth: " + (kDir / "native" / "ref0.png").string() +
                ": integer depth (8-bit) without \"depth_scale\": its values are likely "
                "millimetres; set \"depth_scale\": 0.001"),
            std::string::npos)
      << integer.error().message;
  m["components"][1]["depth_scale"] = 1;
  auto color = load(m);
  ASSERT_TRUE(color) << color.error().message;
  auto pixels = load_component(color->components[1]);
  ASSERT_FALSE(pixels);
  EXPECT_NE(pixels.error().message.find("ref0.png: a color image given as depth (3 channels "
                                        "that differ)"),
            std::string::npos)
      << pixels.error().message;
}

// "depth_uncertainty" (warp/warp.hpp's DepthUncertainty): absent is exact; read as given;
// refused, naming the field, when a term is negative, missing or unknown.
TEST_F(SceneTest, DepthUncertaintyIsReadAndChecked) {
  Json m = manifest();
  auto exact = load(m);
  ASSERT_TRUE(exact) << exact.error().message;
  EXPECT_TRUE(exact->components[0].uncertainty.exact());
  m["components"][1]["depth_uncertainty"] = Json{{"sigma", {0.001, 0.0025, 0.0}}, {"step", 0.001}};
  auto noisy = load(m);
  ASSERT_TRUE(noisy) << noisy.error().message;
  const DepthUncertainty& u = noisy->components[1].uncertainty;
  EXPECT_EQ(u, (DepthUncertainty{0.001, 0.0025, 0.0, 0.001}));
  EXPECT_DOUBLE_EQ(u.sigma(2.0), 0.001 + 0.005);
  EXPECT_TRUE(noisy->components[0].uncertainty.exact());
  m["components"][1]["depth_uncertainty"]["sigma"][1] = -0.1;
  auto negative = load(m);
  ASSERT_FALSE(negative);
  EXPECT_NE(negative.error().message.find("components[1].depth_uncertainty.sigma[1]: must be >= 0"),
            std::string::npos)
      << negative.error().message;
  m["components"][1]["depth_uncertainty"] = Json{{"sigma", {0.001, 0.002}}};
  EXPECT_NE(load(m).error().message.find("depth_uncertainty.sigma"), std::string::npos);
  m["components"][1]["depth_uncertainty"] = Json{{"sigmas", {0.0, 0.0, 0.0}}};
  EXPECT_NE(load(m).error().message.find("unknown field \"sigmas\""), std::string::npos);
}

// estimate_depth_uncertainty: a slanted plane (z 1.5 .. 6) with a nearer box on it and a hole,
// its depth noisy as sigma(z) says: exact depth is estimated exact; sigma = 0.25% z and
// 1.5e-3 z² are told apart and their coefficient found within a factor of 1.5.
TEST(DepthNoiseEstimate, FindsTheModelThatMadeTheNoise) {
  const int w = 320, h = 240;
  auto capture = [&](double b, double c) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n01;
    Image d(w, h, 1);
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        double disp = 1 / 1.5 + (1 / 6.0 - 1 / 1.5) * i / (w - 1);  // a plane: affine
        if (i > 100 && i < 160 && j > 80 && j < 140) disp *= 1.6;   // the box, nearer
        if (i < 20 && j < 20) disp = 0;                             // no data
        const double z = 1 / disp;
        const double noisy = disp > 0 ? z + (b * z + c * z * z) * n01(rng) : 0;
        d.pixels[std::size_t(j) * w + i] = noisy > 0 ? float(1 / noisy) : 0.f;
      }
    }
    return d;
  };
  EXPECT_TRUE(estimate_depth_uncertainty(capture(0, 0)).exact());
  const DepthUncertainty mvs = estimate_depth_uncertainty(capture(0.0025, 0));
  EXPECT_EQ(mvs.c, 0);
  EXPECT_GT(mvs.b, 0.0025 / 1.5);
  EXPECT_LT(mvs.b, 0.0025 * 1.5);
  const DepthUncertainty kinect = estimate_depth_uncertainty(capture(0, 1.5e-3));
  EXPECT_EQ(kinect.b, 0);
  EXPECT_GT(kinect.c, 1.5e-3 / 1.5);
  EXPECT_LT(kinect.c, 1.5e-3 * 1.5);
  EXPECT_TRUE(estimate_depth_uncertainty(Image(8, 8, 1)).exact());  // too few windows
}

// --check's line shows the noise the depth shows, and the declared model where it differs.
TEST(DepthNoiseEstimate, CheckLineShowsIt) {
  ComponentCheck c;
  c.name = "ref0", c.width = 64, c.height = 48, c.valid_fraction = 1, c.depth_min = 1;
  c.depth_max = 2;
  const std::string plain = format_check_line(c, "m");
  EXPECT_EQ(plain.find("noise"), std::string::npos) << plain;
  c.estimated.b = 0.00251;
  EXPECT_EQ(format_check_line(c, "m"), plain + "  noise sigma 0.251% z");
  c.declared.c = 1.5e-3;
  EXPECT_EQ(format_check_line(c, "m"), plain + "  noise sigma 0.251% z (declared 1.50e-03 z^2)");
  c.declared = c.estimated;
  EXPECT_EQ(format_check_line(c, "m"), plain + "  noise sigma 0.251% z");
}

// XXH64 of the reference implementation (seed 0): empty, short, and one 32-byte stripe + tail.
TEST(Fingerprint, Xxh64MatchesTheReference) {
  EXPECT_EQ(xxh64(""), 0xEF46DB3751D8E999ull);
  EXPECT_EQ(xxh64("a"), 0xD24EC4F1A98C6E5Bull);
  EXPECT_EQ(xxh64("abc"), 0x44BC2CF5AD770999ull);
  EXPECT_EQ(xxh64("Nobody inspects the spammish repetition"), 0xFBCEA83C8A378BF1ull);
  const std::string text(1000, 'x');  // fed in uneven parts: the same digest
  Xxh64 parts;
  for (std::size_t at = 0, n = 1; at < text.size(); at += n, n = n * 3 % 37 + 1)
    parts.update(text.data() + at, std::min(n, text.size() - at));
  EXPECT_EQ(parts.digest(), xxh64(text));
  EXPECT_EQ(canonical_json(Json::parse(R"({"b": [1.0, 2.50], "a": "x"})")),
            R"({"a":"x","b":[1,2.5]})");
}

// Reformatting the manifest keeps its fingerprint; a changed field, or a replaced depth file,
// is named.
TEST_F(SceneTest, FingerprintIsOfTheContentAndNamesWhatChanged) {
  const fs::path dir = kDir / "native";
  const Json m = manifest();
  auto a = load(m, "fp.json");
  ASSERT_TRUE(a) << a.error().message;
  std::string pretty = m.dump(4);  // other whitespace, and "./" before a file name
  const std::string color = m["components"][0]["color"].get<std::string>();
  pretty.replace(pretty.find('"' + color + '"'), color.size() + 2, "\"./" + color + "\"");
  ASSERT_TRUE(write_file_atomic(dir / "fp_pretty.json", pretty));
  auto b = load_scene(dir / "fp_pretty.json");
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_NE(a->fingerprint.legacy, b->fingerprint.legacy);  // the bytes differ
  EXPECT_EQ(fingerprint_difference(a->fingerprint, b->fingerprint, *b), "");

  Json moved = m;
  moved["components"][1]["camera"] = m["components"][2]["camera"];
  auto c = load(moved, "fp_moved.json");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(fingerprint_difference(a->fingerprint, c->fingerprint, *c),
            "component \"" + m["components"][1]["name"].get<std::string>() +
                "\": field \"camera\" changed");

  // The same manifest, its depth file of component 2 replaced by another of the same size.
  const std::string depth = m["components"][2]["depth"].get<std::string>();
  const std::string other = m["components"][3]["depth"].get<std::string>();
  fs::copy_file(dir / depth, dir / "fp_depth_copy.bin", fs::copy_options::overwrite_existing);
  fs::copy_file(dir / other, dir / depth, fs::copy_options::overwrite_existing);
  auto d = load(m, "fp.json");
  fs::copy_file(dir / "fp_depth_copy.bin", dir / depth, fs::copy_options::overwrite_existing);
  ASSERT_TRUE(d) << d.error().message;
  const std::string what = fingerprint_difference(a->fingerprint, d->fingerprint, *d);
  EXPECT_NE(what.find("component \"" + m["components"][2]["name"].get<std::string>() +
                      "\": depth file " + (dir / depth).string() + " changed ("),
            std::string::npos)
      << what;
  // Skipped components are not read: their files are not compared.
  auto skipped = load_scene(dir / "fp.json", {m["components"][2]["name"].get<std::string>()});
  ASSERT_TRUE(skipped);
  EXPECT_EQ(fingerprint_difference(d->fingerprint, skipped->fingerprint, *skipped), "");
  EXPECT_EQ(merge_fingerprints(d->fingerprint, skipped->fingerprint).components[2].depth,
            d->fingerprint.components[2].depth);
}

// A conversion declares the noise it finds (ibr-scene --from-..., without --exact-depth): on a
// reference whose depth carries 0.25% of z, the model within a factor of 1.5 of that; none on
// exact depth; a declared model is kept.
TEST_F(SceneTest, DeclareDepthNoiseSetsWhatTheDepthShows) {
  auto s = load_scene(kDir / "native" / "scene.json");
  ASSERT_TRUE(s);
  Json m = manifest();
  const std::size_t exr = 1;  // a z-depth EXR component of the fixture
  ASSERT_EQ(m["components"][exr]["depth"].get<std::string>().find(".exr") != std::string::npos,
            true);
  auto ref = load_component(s->components[exr]);
  ASSERT_TRUE(ref);
  Image noisy = ref->depth;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  for (float& z : noisy.pixels) z = z > 0 ? float(z * (1 + 0.0025 * n01(rng))) : z;
  ASSERT_TRUE(write_image(kDir / "native" / "noisy.exr", noisy));
  m["components"][exr]["depth"] = "noisy.exr";
  m["components"][exr].erase("depth_channel");
  m["components"][0]["depth_uncertainty"] = uncertainty_json({0.001, 0, 0, 0});
  auto set = declare_depth_noise(m, kDir / "native" / "t.json");
  ASSERT_TRUE(set) << set.error().message;
  EXPECT_EQ(*set, 1);
  for (std::size_t k = 0; k < m["components"].size(); ++k)
    EXPECT_EQ(m["components"][k].contains("depth_uncertainty"), k == 0 || k == exr) << k;
  EXPECT_EQ(m["components"][0]["depth_uncertainty"], uncertainty_json({0.001, 0, 0, 0}));
  auto loaded = load(m);
  ASSERT_TRUE(loaded) << loaded.error().message;
  const DepthUncertainty u = loaded->components[exr].uncertainty;
  EXPECT_GT(u.b, 0.0025 / 1.5);
  EXPECT_LT(u.b, 0.0025 * 1.5);
}

TEST_F(SceneTest, AllInvalidDepthIsRefusedOnLoad) {
  Image zeros(64, 48, 1);
  ASSERT_TRUE(write_image(kDir / "native" / "zeros.exr", zeros));
  Json m = manifest();
  m["components"][3]["depth"] = "zeros.exr";
  auto s = load(m);
  ASSERT_TRUE(s);  // headers are fine
  auto d = load_component(s->components[3]);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("zeros.exr: depth has no valid pixel"), std::string::npos);
}

}  // namespace
}  // namespace ibr

namespace ibr {
namespace {

// The sky at import (scene/sky.hpp): Blender's 1e10, a half-float 65504 and +Inf are found; a
// sensor's range clamp close to the rest, a far value on too few pixels, and depth without
// either are not.
TEST(Sky, FoundWhereNoRayHit) {
  auto depth_with = [](float far, int far_pixels) {
    Image d(100, 100, 1);
    for (std::size_t p = 0; p < d.pixels.size(); ++p) d.pixels[p] = 2.f + float(p % 97) * 0.1f;
    for (int p = 0; p < far_pixels; ++p) d.pixels[std::size_t(p) * 7] = far;
    return d;
  };
  auto blender = find_sky_value(depth_with(1e10f, 900));
  ASSERT_TRUE(blender);
  EXPECT_EQ(blender->value, double(1e10f));
  EXPECT_EQ(blender->pixels, 900u);
  EXPECT_NEAR(blender->rest_max, 11.6, 1e-5);
  EXPECT_EQ(sky_depth_max(*blender), double(1e10f));
  auto half = find_sky_value(depth_with(65504.f, 50));
  ASSERT_TRUE(half);
  EXPECT_EQ(half->value, 65504.0);
  auto inf = find_sky_value(depth_with(std::numeric_limits<float>::infinity(), 3));
  ASSERT_TRUE(inf);
  EXPECT_EQ(inf->value, 0.0);
  EXPECT_EQ(inf->pixels, 3u);
  EXPECT_GT(sky_depth_max(*inf), 3e38);                 // +Inf alone
  EXPECT_FALSE(find_sky_value(depth_with(12.f, 900)));  // a range clamp near the rest
  EXPECT_FALSE(find_sky_value(depth_with(1e10f, 5)));   // too few pixels for a sky
  EXPECT_FALSE(find_sky_value(depth_with(2.f, 0)));     // no sky at all
}

}  // namespace
}  // namespace ibr
