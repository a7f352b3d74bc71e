// The renderer against ibr-synth's ground truth on the dining room: a regression guard on the
// accuracy measured by scripts/accuracy-vs-time (README), and ground truth sanity.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "render/render.hpp"
#include "render/scene_render.hpp"
#include "scene/scene.hpp"
#include "support/scratch.hpp"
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

TEST(SynthRender, DiningNovelViewTriangleModeRegressionGuard) {
  // scripts/accuracy-vs-time's scene and its first novel view.
  const fs::path dir = testdata::scratch("synth_render/dining");
  ASSERT_TRUE(synth::write_scene("dining", dir, 5, 640, 480));
  auto scene = load_scene(dir / "scene.json");
  ASSERT_TRUE(scene) << scene.error().message;
  auto state = load_draw_list(*scene, initial_state(*scene));
  ASSERT_TRUE(state) << state.error().message;
  const std::vector<DrawItem>& items = state->items;
  Camera novel =
      *camera_from_look_at({{0.499, 1.75, 1.798}, {0, 0.9, -0.55}, {0, 1, 0}, 55.0}, 640, 480);
  auto context = gl::create_context();
  ASSERT_TRUE(context);
  auto synth_scene = synth::make_scene("dining");
  ASSERT_TRUE(synth_scene);
  auto gt = synth::rasterize(*synth_scene, novel, **context);
  ASSERT_TRUE(gt);
  RenderSettings s;
  auto r = render(items, novel, s, context->get());
  ASSERT_TRUE(r);
  // Measured 27.56 dB for this view (scripts/accuracy-vs-time, novel0); guard: minus 0.5 dB.
  EXPECT_GE(psnr_vs_truth(r->color, *gt), 27.56 - 0.5);
  // Point mode at 1 px on the same view: measured 25.73 dB.
  s.mode = RenderMode::kPoint;
  auto p = render(items, novel, s, nullptr);
  ASSERT_TRUE(p);
  EXPECT_GE(psnr_vs_truth(p->color, *gt), 25.73 - 0.5);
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
  auto r = render({it}, scene->components[1].camera, s, nullptr);
  ASSERT_TRUE(r);
  auto context = gl::create_context();
  auto gt = synth::rasterize(*synth::make_scene("teapot"), scene->components[1].camera, **context);
  ASSERT_TRUE(gt);
  EXPECT_GE(psnr_vs_truth(r->color, *gt), 45.0);
}

}  // namespace
}  // namespace ibr
