// Importers round-trip: transforms.json / COLMAP / thesis list -> manifest -> cameras and
// warps equal the direct computation from the same poses.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/file_io.hpp"
#include "scene/importers.hpp"
#include "scene/scene.hpp"
#include "support/analytic.hpp"
#include "support/scratch.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;
const fs::path kDir = testdata::scratch("importers");
constexpr int kW = 80, kH = 60, kN = 3;

Camera direct(int k) {
  return *camera_from_look_at(testdata::view(k), kW, kH);
}

double camera_diff(const Camera& a, const Camera& b) {
  double d = glm::length(a.eyep - b.eyep);
  for (int c = 0; c < 3; ++c) d = std::max(d, glm::length(a.P[c] - b.P[c]) / glm::length(a.P[c]));
  return d;
}

// Converts, writes the manifest into `out` (a different folder than the inputs, so the
// relative paths are exercised), loads it back, and checks cameras and one warp.
void check_round_trip(const Result<Json>& m, const fs::path& out, double depth_tol) {
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_TRUE(write_manifest(out, *m));
  auto s = load_scene(out);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->components.size(), std::size_t(kN));
  for (int k = 0; k < kN; ++k)
    EXPECT_LT(camera_diff(s->components[k].camera, direct(k)), 1e-12) << k;
  // Warp ref0 -> ref2 from the imported data and from the analytic depth directly.
  auto d0 = load_component(s->components[0]);
  ASSERT_TRUE(d0) << d0.error().message;
  Camera src = direct(0), dst = direct(2);
  testdata::Rendered r = testdata::render(src, DepthKind::kZ);
  Image disp = disparity_map(src, r.depth, DepthKind::kZ, 1.0);
  std::vector<glm::dvec2> want(disp.pixels.size(), glm::dvec2(-1)), got = want;
  auto collect = [](const glm::dmat4& A, const Image& dm, std::vector<glm::dvec2>& positions) {
    for_each_warped_pixel(A, dm, 0, dm.height, [&](int i, int j, double x, double y, double) {
      positions[std::size_t(j) * dm.width + i] = {x, y};
    });
  };
  collect(warp_matrix(src, glm::dmat4(1.0), dst), disp, want);
  collect(warp_matrix(s->components[0].camera, glm::dmat4(1.0), s->components[2].camera),
          d0->disparity, got);
  double worst = 0;
  for (std::size_t k = 0; k < want.size(); ++k) {
    ASSERT_EQ(want[k].x < 0, got[k].x < 0) << k;
    if (want[k].x >= 0) worst = std::max(worst, glm::length(want[k] - got[k]));
  }
  EXPECT_LT(worst, depth_tol);
}

TEST(Importers, TransformsJsonRoundTrip) {
  ASSERT_TRUE(testdata::write_transforms_scene(kDir / "transforms", kN, kW, kH));
  fs::create_directories(kDir / "out");
  // Depth stored in mm (float) with depth_unit_scale_factor 0.001: 1e-4 px after rescale.
  check_round_trip(
      manifest_from_transforms(kDir / "transforms" / "transforms.json", kDir / "out" / "t.json"),
      kDir / "out" / "t.json", 1e-4);
}

TEST(Importers, ColmapRoundTrip) {
  ASSERT_TRUE(testdata::write_colmap_scene(kDir / "colmap", kN, kW, kH));
  fs::create_directories(kDir / "out");
  ColmapImport in{kDir / "colmap" / "sparse", kDir / "colmap" / "depth", {}, 1.0};
  check_round_trip(manifest_from_colmap(in, kDir / "out" / "c.json"), kDir / "out" / "c.json",
                   1e-9);
}

TEST(Importers, ThesisListRoundTrip) {
  ASSERT_TRUE(testdata::write_list_scene(kDir / "list", kN, kW, kH));
  fs::create_directories(kDir / "out");
  // Range depth in float: converting range -> z loses a few ulps; 1e-4 px.
  check_round_trip(manifest_from_list(kDir / "list" / "list.txt", kDir / "out" / "l.json"),
                   kDir / "out" / "l.json", 1e-4);
}

TEST(Importers, RefusalsNameFileAndPlace) {
  ASSERT_TRUE(testdata::write_colmap_scene(kDir / "colmap", kN, kW, kH));
  ASSERT_TRUE(testdata::write_colmap_scene(kDir / "colmap_bad", kN, kW, kH));
  ASSERT_TRUE(write_file_atomic(kDir / "colmap_bad" / "sparse" / "cameras.txt",
                                "# c\n1 OPENCV 80 60 70 70 40 30 0.1 0 0 0\n"));
  ColmapImport in{kDir / "colmap_bad" / "sparse", kDir / "colmap_bad" / "depth", {}, 1.0};
  auto r = manifest_from_colmap(in, kDir / "out" / "x.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("cameras.txt:2: camera model OPENCV is not supported"),
            std::string::npos)
      << r.error().message;
  auto nodepth = manifest_from_colmap({kDir / "colmap" / "sparse", kDir / "out", {}, 1.0},
                                      kDir / "out" / "x.json");
  ASSERT_FALSE(nodepth);
  EXPECT_NE(nodepth.error().message.find("images.txt:2: no depth map for ref0.png"),
            std::string::npos)
      << nodepth.error().message;
}

// The text parsers alone (fuzz/colmap.cpp and fuzz/list.cpp feed them).
TEST(Importers, ColmapTextParsers) {
  auto cams = parse_colmap_cameras("# c\n3 SIMPLE_PINHOLE 4 3 5 2 1.5\r\n", "cameras.txt");
  ASSERT_TRUE(cams) << cams.error().message;
  ASSERT_EQ(cams->count(3), 1u);
  EXPECT_EQ(cams->at(3).fx, 5.0);
  EXPECT_EQ(cams->at(3).fy, 5.0);
  auto ims = parse_colmap_images("1 0 1 0 0 1 2 3 3 c.png\n\n", "images.txt");
  ASSERT_TRUE(ims) << ims.error().message;
  ASSERT_EQ(ims->size(), 1u);
  EXPECT_EQ((*ims)[0].camera_id, 3);
  EXPECT_EQ((*ims)[0].name, "c.png");
  // A half turn about x: world_from_camera = R^T, eye = -R^T t.
  EXPECT_EQ((*ims)[0].world_from_camera[1][1], -1.0);
  EXPECT_EQ((*ims)[0].world_from_camera[3], glm::dvec4(-1, 2, 3, 1));
  // The same half turn from a quaternion whose squares overflow (found reviewing fuzz/colmap).
  auto huge = parse_colmap_images("1 0 1e200 0 0 1 2 3 3 c.png\n\n", "images.txt");
  ASSERT_TRUE(huge) << huge.error().message;
  EXPECT_EQ((*huge)[0].world_from_camera, (*ims)[0].world_from_camera);
  EXPECT_FALSE(parse_colmap_images("1 0 1e-13 0 0 1 2 3 3 c.png\n\n", "images.txt"));
  EXPECT_EQ(parse_colmap_images("", "images.txt").error().message, "images.txt: no images");
  // A name with a NUL byte would open "c.png"; one not UTF-8 made dump_json throw
  // (fuzz/regressions/colmap).
  for (const std::string& name : {std::string("c.png\0x", 7), std::string("c\xff.png")}) {
    auto bad = parse_colmap_images("1 1 0 0 0 0 0 0 1 " + name + "\n\n", "images.txt");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().message, "images.txt:1: NAME must be UTF-8 text without NUL bytes");
  }
}

TEST(Importers, ListTextParser) {
  auto e = parse_list("# thesis\na.png a.exr # first\n\n\tb.png\tb.exr\n", "list.txt");
  ASSERT_TRUE(e) << e.error().message;
  ASSERT_EQ(e->size(), 2u);
  EXPECT_EQ((*e)[1].line, 4);
  EXPECT_EQ((*e)[1].image, "b.png");
  EXPECT_EQ((*e)[1].depth_camera, "b.exr");
  EXPECT_EQ(parse_list("a.png\n", "list.txt").error().message,
            "list.txt:1: expected two paths: IMAGE DEPTH_CAMERA_EXR");
  EXPECT_EQ(parse_list("# none\n", "list.txt").error().message, "list.txt: lists no image");
  EXPECT_EQ(parse_list(std::string("a.png b\0.exr\n", 14), "list.txt").error().message,
            "list.txt:1: paths must be UTF-8 text without NUL bytes");
}

}  // namespace
}  // namespace ibr
