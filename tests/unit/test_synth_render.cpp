// The renderer against ibr-synth's ground truth on the dining room: a regression guard on the
// accuracy measured by scripts/accuracy-vs-time (docs/performance.md), and ground truth sanity.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

#include "camera/camera_path.hpp"
#include "core/file_io.hpp"
#include "pipeline/scene_render.hpp"
#include "render/render.hpp"
#include "render/render_context.hpp"
#include "scene/pack.hpp"
#include "scene/scene.hpp"
#include "support/scratch.hpp"
#include "support/test_context.hpp"
#include "synth/depth_noise.hpp"
#include "synth/raster.hpp"
#include "synth/synth.hpp"
#include "synth/write.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

// PSNR (8-bit sRGB) over the pixels where the ground truth has a surface; holes count black.
double psnr_vs_truth(const Image& render, const synth::Raster& gt) {
  double se = 0;
  std::size_t n = 0;
  for (int j = 0; j < gt.z.height; ++j) {
    for (int i = 0; i < gt.z.width; ++i) {
      if (gt.z.at(i, j) <= 0) continue;
      const bool hole = render.at(i, j, 3) <= 0;
      for (int c = 0; c < 3; ++c) {
        const double d = (hole ? 0.0 : linear_to_srgb(render.at(i, j, c))) -
                         linear_to_srgb(gt.color.at(i, j, c));
        se += d * d;
      }
      n += 3;
    }
  }
  return 10 * std::log10(1.0 / (se / n));
}

// scripts/accuracy-vs-time's scene (5 references of 640x480), written once for the suite.
class DiningRoom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = testdata::scratch("synth_render/dining");
    ASSERT_TRUE(synth::write_scene("dining", dir, 5, 640, 480));
    auto s = load_scene(dir / "scene.json");
    ASSERT_TRUE(s) << s.error().message;
    scene_ = std::move(*s);
    auto l = load_draw_list(testdata::pool(), *scene_, initial_state(*scene_));
    ASSERT_TRUE(l) << l.error().message;
    list_ = std::move(*l);
    auto c = gl::create_context();
    ASSERT_TRUE(c);
    context_ = std::move(*c);
    auto m = synth::make_scene("dining");
    ASSERT_TRUE(m);
    synth_ = std::move(*m);
  }
  static void TearDownTestSuite() { list_.reset(), scene_.reset(), context_.reset(); }
  static Camera view(const glm::dvec3& eye) {
    return *camera_from_look_at({eye, {0, 0.9, -0.55}, {0, 1, 0}, 55.0}, 640, 480);
  }
  static std::optional<Scene> scene_;
  static std::optional<DrawList> list_;
  static std::unique_ptr<gl::Context> context_;
  static std::optional<synth::Scene> synth_;
};
std::optional<Scene> DiningRoom::scene_;
std::optional<DrawList> DiningRoom::list_;
std::unique_ptr<gl::Context> DiningRoom::context_;
std::optional<synth::Scene> DiningRoom::synth_;

TEST_F(DiningRoom, NovelViewTriangleModeRegressionGuard) {
  // The scene's first novel view (scripts/accuracy-vs-time, novel0).
  ASSERT_TRUE(list_ && context_ && synth_);
  const std::vector<DrawItem>& items = list_->items;
  const Camera novel = view({0.499, 1.75, 1.798});
  auto gt = synth::rasterize(*synth_, novel, *context_);
  ASSERT_TRUE(gt);
  RenderSettings s;
  auto r = render(testdata::context(), items, novel, s);
  ASSERT_TRUE(r);
  // Measured 27.56 dB for this view (scripts/accuracy-vs-time, novel0); guard: minus 0.5 dB.
  EXPECT_GE(psnr_vs_truth(r->color, *gt), 27.56 - 0.5);
  // Point mode at 1 px on the same view: measured 25.73 dB.
  s.mode = RenderMode::kPoint;
  auto p = render(testdata::context(), items, novel, s);
  ASSERT_TRUE(p);
  EXPECT_GE(psnr_vs_truth(p->color, *gt), 25.73 - 0.5);
}

// Pruning (render/prune.hpp), from novel0 and from far round the references' arc (55 degrees
// along the 60-degree orbit of scripts/bench-path), where the references see the chairs and
// table edges against holes: the pruned render has the unpruned one's coverage, pixel for
// pixel, and the same accuracy against the ground truth (within 0.1 dB), from fewer
// triangles.
TEST_F(DiningRoom, PruningKeepsEveryPixel) {
  ASSERT_TRUE(list_ && context_ && synth_);
  for (const glm::dvec3 eye : {glm::dvec3{0.499, 1.75, 1.798}, glm::dvec3{1.966, 1.75, 0.827}}) {
    const Camera v = view(eye);
    RenderSettings s;
    s.aovs.z = true;
    auto pruned = render(testdata::context(), list_->items, v, s);
    s.prune = false;
    auto whole = render(testdata::context(), list_->items, v, s);
    ASSERT_TRUE(pruned && whole);
    EXPECT_LT(pruned->stats.triangles_drawn * 10, whole->stats.triangles_drawn * 8);
    // Which reference's sample wins moves depths at silhouettes and corners by under 1%, and
    // no more (a seam's fragment on the display's near plane, which the unpruned render had
    // before seams took their depth from their ends, showed here as 1 pixel).
    std::size_t coverage_differs = 0, far = 0;
    for (std::size_t p = 0; p < pruned->z.pixels.size(); ++p) {
      const float za = pruned->z.pixels[p], zb = whole->z.pixels[p];
      coverage_differs += (za > 0) != (zb > 0);
      far += za > 0 && zb > 0 && std::abs(za - zb) > 1e-2f * zb;
    }
    EXPECT_EQ(coverage_differs, 0u) << eye.x;
    EXPECT_EQ(far, 0u) << eye.x;
    auto gt = synth::rasterize(*synth_, v, *context_);
    ASSERT_TRUE(gt);
    EXPECT_GE(psnr_vs_truth(pruned->color, *gt), psnr_vs_truth(whole->color, *gt) - 0.1) << eye.x;
  }
}

TEST(SynthRender, ReferenceSelfViewMatchesGroundTruth) {
  // A reference rendered from its own camera in point mode is its own image: the synthetic
  // references are exactly the ground truth of their cameras (to 8-bit quantization).
  const fs::path dir = testdata::scratch("synth_render/teapot");
  ASSERT_TRUE(synth::write_scene("teapot", dir, 2, 160, 120));
  auto scene = load_scene(dir / "scene.json");
  ASSERT_TRUE(scene);
  ComponentData d = *load_component(scene->components[1]);
  DrawItem it;
  it.info = &scene->components[1];
  it.data = &d;
  RenderSettings s;
  s.mode = RenderMode::kPoint;
  auto r = render(testdata::context(), {it}, scene->components[1].camera, s);
  ASSERT_TRUE(r);
  auto context = gl::create_context();
  auto gt = synth::rasterize(*synth::make_scene("teapot"), scene->components[1].camera, **context);
  ASSERT_TRUE(gt);
  EXPECT_GE(psnr_vs_truth(r->color, *gt), 45.0);
}

// No fragment lands on the display's near plane along a camera path: a seam's ill-conditioned
// plane (render/mesh.hpp) put 11 there, in 9 of the 120 frames of scripts/bench-path's orbit
// before seams took their depth from their block's plane. Every third frame of a 60-degree
// orbit about the room's center, drawn as a path draws them (one RenderContext), pruned and not
// (with the seams drawn as ordinary triangles: 12 and 22 such pixels).
TEST_F(DiningRoom, NoFragmentOnTheDisplaysNearPlaneAlongAnOrbit) {
  ASSERT_TRUE(list_ && context_);
  const std::vector<Camera> path = orbit_path(view({0, 1.75, 1.85}), {0, 0.9, -0.55}, {0, 1, 0}, 120,
                                                 {0, 60, false}, 0);
  for (const bool prune : {true, false}) {
    RenderSettings s;
    s.aovs.z = true;
    s.prune = prune;
    std::size_t near = 0, covered = 0;
    for (std::size_t k = 0; k < path.size(); k += 3) {
      auto r = render(testdata::context(), list_->items, path[k], s);
      ASSERT_TRUE(r) << r.error().message;
      for (const float z : r->z.pixels) near += z > 0 && z<1e-3f, covered += z> 0;
    }
    EXPECT_GT(covered, 40u * 200000);
    EXPECT_EQ(near, 0u) << prune;
  }
}

// Captured depth (docs/design.md §3) against exact depth: the room at 320x240 with ibr-synth's
// mvs noise (sigma 0.25% of z) and with sigma 0.8% of z, each with flying pixels and holes at
// depth edges, packed (which fuses the depth across the references) and rendered with
// ibr-render's defaults (triangle mode, the holes near what a reference saw filled). Issue 30's
// bounds: novel views within 1.5 and 3 dB of the exact depth's; a reference's own view near
// the exact depth's; and the fusion wins on the unfused depth.
TEST(CapturedDepth, NoisyCapturesRenderNearExactDepth) {
  auto context = gl::create_context();
  ASSERT_TRUE(context);
  const synth::Scene room = *synth::make_scene("dining");
  const fs::path dir = testdata::scratch("synth_render/captured");
  auto write = [&](const std::string& name, const char* noise) {
    auto n = synth::parse_depth_noise(noise);
    EXPECT_TRUE(n);
    EXPECT_TRUE(synth::write_scene("dining", dir / name, 5, 320, 240, synth::Layout::kFront,
                                   gl::Backend::kAuto, *n));
    return dir / name / "scene.json";
  };
  auto pack = [&](const fs::path& manifest, const std::string& name) {
    const Json doc = *parse_json(*read_text_file(manifest, JsonLimits{}.max_bytes), manifest);
    EXPECT_TRUE(pack_scene(*scene_from_json(doc, manifest), doc, dir / name));
    return dir / name / "scene.json";
  };
  const std::vector<Camera> novel = {
      *camera_from_look_at({{0.499, 1.75, 1.798}, {0, 0.9, -0.55}, {0, 1, 0}, 55.0}, 320, 240),
      *camera_from_look_at({{-0.334, 1.70, 1.827}, {0, 0.9, -0.55}, {0, 1, 0}, 55.0}, 320, 240),
      *camera_from_look_at({{0.1395, 1.6, 1.445}, {0, 0.9, -0.55}, {0, 1, 0}, 55.0}, 320, 240)};
  RenderSettings s;  // ibr-render's defaults
  s.fill_holes = HoleFill::kNear;
  // Mean PSNR over the novel views, and of ref0's own view.
  auto measure = [&](const fs::path& manifest) {
    const Scene scene = *load_scene(manifest);
    const DrawList list = *load_draw_list(testdata::pool(), scene, initial_state(scene));
    double sum = 0;
    for (const Camera& c : novel) {
      auto r = render(testdata::context(), list.items, c, s);
      EXPECT_TRUE(r);
      sum += psnr_vs_truth(r->color, *synth::rasterize(room, c, **context));
    }
    const Camera& own = scene.components[0].camera;
    auto r = render(testdata::context(), list.items, own, s);
    EXPECT_TRUE(r);
    return std::pair(sum / double(novel.size()),
                     psnr_vs_truth(r->color, *synth::rasterize(room, own, **context)));
  };
  const auto exact = measure(write("exact", "none"));
  const fs::path mvs = write("mvs", "mvs");
  const auto raw = measure(mvs);
  const auto fused = measure(pack(mvs, "mvs_packed"));
  const auto wide = measure(pack(write("wide", "0,0.008,0"), "wide_packed"));
  std::printf(
      "novel / own view dB: exact %.2f / %.2f, mvs unfused %.2f / %.2f, fused %.2f / %.2f, "
      "0.8%% fused %.2f / %.2f\n",
      exact.first, exact.second, raw.first, raw.second, fused.first, fused.second, wide.first,
      wide.second);
  EXPECT_GE(fused.first, exact.first - 1.5);
  EXPECT_GE(wide.first, exact.first - 3.0);
  // The own view: 30 dB or more at 640x480 (scripts/accuracy-vs-time); at this size the exact
  // depth's is 30.3 dB, and the noisy ones stay within 1 dB of it.
  EXPECT_GE(fused.second, exact.second - 1.0);
  EXPECT_GE(wide.second, exact.second - 1.0);
  EXPECT_GE(fused.first, raw.first + 0.5);

  // Pruning takes the noise's band (render/prune.hpp): the noisy references are pruned as
  // exact ones are, for what the z-test would show anyway.
  const Scene packed = *load_scene(dir / "mvs_packed" / "scene.json");
  const DrawList list = *load_draw_list(testdata::pool(), packed, initial_state(packed));
  auto pruned = render(testdata::context(), list.items, novel[0], s);
  RenderSettings whole = s;
  whole.prune = false;
  auto unpruned = render(testdata::context(), list.items, novel[0], whole);
  ASSERT_TRUE(pruned && unpruned);
  EXPECT_GT(pruned->stats.triangles_pruned * 3, pruned->stats.triangles_built);
  const synth::Raster gt = *synth::rasterize(room, novel[0], **context);
  EXPECT_NEAR(psnr_vs_truth(pruned->color, gt), psnr_vs_truth(unpruned->color, gt), 0.15);
}

}  // namespace
}  // namespace ibr
