// Editing III (thesis §6.2-6.3) on ground truth: paint committed from one view holds in
// another, erase-paint and the eraser give back the state before, paint travels with cut,
// paste and import, and painting light changes every touched pixel by exactly the formula.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/import.hpp"
#include "edit/paint.hpp"
#include "pipeline/scene_render.hpp"
#include "raster/paint_ops.hpp"
#include "render/normals.hpp"
#include "support/analytic.hpp"
#include "support/scratch.hpp"
#include "support/test_context.hpp"
#include "synth/raster.hpp"
#include "synth/write.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

class PaintTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testdata::scratch("paint"));
    ASSERT_TRUE(synth::write_scene("teapot", *dir_ / "teapot", 2, 320, 240));
    synth_ = new synth::Scene(*synth::make_scene("teapot"));
    for (const synth::Object& o : synth_->objects) spout_ = o.name == "spout" ? o.id : spout_;
    context_ = std::move(*gl::create_context());
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete synth_;
    context_.reset();
  }
  static Workspace teapot() { return *open_workspace(*dir_ / "teapot/scene.json", ""); }
  static RenderResult draw(const Workspace& w, const Camera& cam) {
    return std::move(render_scene(testdata::context(), w.scenes, w.state, cam, {}, {})->result);
  }
  // The ground-truth spout pixels of `cam`.
  static Mask spout_mask(const Camera& cam) {
    synth::Raster gt = *synth::rasterize(*synth_, cam, *context_);
    Mask m(gt.object.pixels.size());
    for (std::size_t p = 0; p < m.size(); ++p) m[p] = gt.object.pixels[p] == spout_;
    return m;
  }
  // Hits of `region` in view A (with landing) and the canvas rendered there.
  static Hits hits_of(const Workspace& w, const DisplayView& view, const Mask& region,
                      std::vector<glm::vec3>* display = nullptr) {
    DrawList list = *load_draw_list(testdata::pool(), w.scenes, w.state);
    RenderResult shown = *render_view(testdata::context(), w.state, list, view.camera);
    if (display) *display = make_canvas(shown.color).color;
    Selection sel{view.camera.width, view.camera.height, region};
    return *classify_against(testdata::pool(), w.state, list, view, sel, kDefaultTolerance, shown.z,
                             true);
  }
  // Paints `region` of `view` (its hits) blue.
  static void paint_blue(Workspace& w, const DisplayView& view, const Mask& region) {
    std::vector<glm::vec3> display;
    const Hits hits = hits_of(w, view, region, &display);
    commit_paint(w.state, hits, std::vector<glm::vec3>(display.size(), glm::vec3(0, 0, 1)));
  }
  static inline fs::path* dir_ = nullptr;
  static inline synth::Scene* synth_ = nullptr;
  static inline std::unique_ptr<gl::Context> context_;
  static inline float spout_ = 0;
};

TEST_F(PaintTest, PaintedSpoutIsRedFromAnotherViewAndEraseRestoresIt) {
  Workspace w = teapot();
  const DisplayView a = w.state.views[0];
  const Camera b = w.scenes[0].components[1].camera;
  const RenderResult before = draw(w, b);
  const Mask region = spout_mask(a.camera);
  std::vector<glm::vec3> display;
  Hits hits = hits_of(w, a, region, &display);
  for (std::size_t p = 0; p < region.size(); ++p) {
    if (region[p]) display[p] = {1, 0, 0};
  }
  commit_paint(w.state, hits, display);
  const RenderResult painted = draw(w, b);
  // Spout pixels of B whose surface A sees (B's ground-truth z back-projected, then checked
  // against A's ground truth).
  synth::Raster gb = *synth::rasterize(*synth_, b, *context_);
  synth::Raster ga = *synth::rasterize(*synth_, a.camera, *context_);
  const glm::dmat3 to_a = glm::inverse(a.camera.P);
  std::size_t both = 0, red = 0;
  for (int j = 0; j < b.height; ++j) {
    for (int i = 0; i < b.width; ++i) {
      const std::size_t p = std::size_t(j) * b.width + i;
      if (gb.object.pixels[p] != spout_) continue;
      const glm::dvec3 x = b.eyep + double(gb.z.pixels[p]) * b.ray(i + 0.5, j + 0.5);
      const glm::dvec3 q = to_a * (x - a.camera.eyep);
      const int u = int(std::floor(q.x / q.z)), v = int(std::floor(q.y / q.z));
      if (u < 0 || v < 0 || u >= a.camera.width || v >= a.camera.height) continue;
      const std::size_t pa = std::size_t(v) * a.camera.width + u;
      if (ga.object.pixels[pa] != spout_ || std::abs(ga.z.pixels[pa] - q.z) > 0.01 * q.z) continue;
      ++both;
      const float* c = &painted.color.pixels[4 * p];
      red += c[0] > 0.8f && c[1] < 0.2f && c[2] < 0.2f;
    }
  }
  std::printf("spout pixels seen by both views: %zu, red in view B: %zu (%.1f%%)\n", both, red,
              100.0 * red / std::max<std::size_t>(both, 1));
  EXPECT_GT(both, 100u);
  EXPECT_GE(double(red), 0.95 * both);
  // Erase Paint over the same region: the render is the one before painting, byte for byte.
  erase_paint(w.state, hits_of(w, a, region));
  EXPECT_TRUE(w.state.layers[0].sublayers[0].paint.empty());
  EXPECT_EQ(draw(w, b).color.pixels, before.color.pixels);
}

TEST_F(PaintTest, TheEraserBeforeTheCommitCommitsNothing) {
  Workspace w = teapot();
  const Json before = state_to_json(w.state);
  DrawList list = *load_draw_list(testdata::pool(), w.scenes, w.state);
  const DisplayView& view = w.state.views[0];
  RenderResult shown = *render_view(testdata::context(), w.state, list, view.camera);
  Canvas canvas = make_canvas(shown.color);
  std::vector<PaintOp> ops(2);
  ops[0].kind = PaintOpKind::kStroke, ops[0].xy = {100, 100, 200, 150};
  ops[1].kind = PaintOpKind::kErase, ops[1].xy = {100, 100, 200, 150};
  ASSERT_TRUE(apply_paint_ops(canvas, ops, {1, 0, 0}, 9));
  Selection sel{canvas.width, canvas.height, canvas.painted};
  Hits hits = *classify_against(testdata::pool(), w.state, list, view, sel, kDefaultTolerance,
                                shown.z, true);
  EXPECT_EQ(hits.count, 0u);
  commit_paint(w.state, hits, canvas.color);
  EXPECT_EQ(state_to_json(w.state), before);
}

TEST_F(PaintTest, PaintTravelsThroughCutPasteAndImport) {
  Workspace w = teapot();
  const DisplayView a = w.state.views[0];
  const Camera b = w.scenes[0].components[1].camera;
  const Mask region = spout_mask(a.camera);
  paint_blue(w, a, region);
  const RenderResult painted = draw(w, b);
  // Cut the spout (its paint goes to the clipboard), paste it back: nothing changes.
  Workspace c = w;
  apply_cut(c.state, hits_of(c, a, region), {});
  EXPECT_FALSE(c.state.clipboard->sublayers[0].paint.empty());
  EXPECT_TRUE(c.state.layers[0].sublayers[0].paint.empty());
  ASSERT_TRUE(apply_paste(c.state, "spout"));
  EXPECT_EQ(draw(c, b).color.pixels, painted.color.pixels);
  // Imported by the world: the base scene is the teapot itself, so the import's render from B
  // shows the same blue spout.
  Workspace base = teapot();
  base.state.layers[0].sublayers[0].masks.assign(base.state.components.size(), "none");
  ImportOptions opt;
  opt.place = Placement::kWorld;
  ASSERT_TRUE(apply_import(base, c, base.state.views[0], opt));
  EXPECT_EQ(draw(base, b).color.pixels, painted.color.pixels);
}

// What a render loads (kDrawOnly: paint in place) draws what painted copies draw. A
// painted spout cut, pasted and moved: each of its pixels is drawn by one item, so the
// reference's own colors take the paint and no copy is made. A copy of it pasted, moved and
// unpainted beside the painted original: its pixels are drawn by two items, painted in one,
// so copies are made and the loaded colors keep the reference's.
TEST_F(PaintTest, PaintInPlaceDrawsWhatPaintedCopiesDraw) {
  Workspace w = teapot();
  const DisplayView a = w.state.views[0];
  const Camera b = w.scenes[0].components[1].camera;
  const Mask region = spout_mask(a.camera);
  paint_blue(w, a, region);
  for (bool copy : {false, true}) {
    SCOPED_TRACE(copy ? "copy" : "cut");
    Workspace c = w;
    CutOptions cut;
    cut.copy = copy;
    apply_cut(c.state, hits_of(c, a, region), cut);
    ASSERT_TRUE(apply_paste(c.state, "spout"));
    Sublayer& pasted = c.state.layers.back().sublayers[0];
    pasted.world_from_object = glm::translate(glm::dmat4(1.0), glm::dvec3(0.05, 0, 0));
    if (copy) pasted.paint.clear();
    const DrawList beside = *load_draw_list(testdata::pool(), c.scenes, c.state);
    const DrawList in_place =
        *load_draw_list(testdata::pool(), c.scenes, c.state, {}, nullptr, kDrawOnly);
    EXPECT_FALSE(beside.colors.empty());
    EXPECT_EQ(in_place.colors.empty(), !copy);
    ASSERT_EQ(in_place.items.size(), beside.items.size());
    ASSERT_GT(in_place.items.size(), c.scenes[0].components.size());  // the moved items too
    std::size_t painted = 0;
    for (std::size_t k = 0; k < in_place.items.size(); ++k) {
      const DrawItem& x = in_place.items[k];
      const DrawItem& y = beside.items[k];
      const BigVector<float>& ref = y.data->color.pixels;
      for (std::size_t p = 0; p < x.data->disparity.pixels.size(); ++p) {
        if (!(x.data->disparity.pixels[p] > 0) || (x.mask && !(*x.mask)[p])) continue;
        for (int ch = 0; ch < 3; ++ch) {
          ASSERT_EQ(x.colors().pixels[3 * p + ch], y.colors().pixels[3 * p + ch]) << k << " " << p;
        }
        painted += y.colors().pixels[3 * p + 2] == 1.f && ref[3 * p + 2] != 1.f;
      }
      if (copy) {
        EXPECT_EQ(x.data->color.pixels, ref);  // left as loaded
      }
    }
    EXPECT_GT(painted, 100u);
    EXPECT_EQ(render_view(testdata::context(), c.state, in_place, b)->color.pixels,
              render_view(testdata::context(), c.state, beside, b)->color.pixels);
  }
}

// A one-reference analytic scene seen from its own camera in point mode: each display pixel
// is one reference pixel, so a lit pixel's change is the formula's exactly.
TEST(Relight, PlanesChangeByExactlyTheFormula) {
  const fs::path dir = testdata::scratch("relight");
  ASSERT_TRUE(testdata::write_native_scene(dir, 1, 160, 120));
  Workspace w = *open_workspace(dir / "scene.json", "");
  w.state.render.mode = RenderMode::kPoint;
  const DisplayView view = w.state.views[0];
  const Camera& cam = view.camera;
  DrawList list = *load_draw_list(testdata::pool(), w.scenes, w.state);
  RenderResult shown = *render_view(testdata::context(), w.state, list, cam);
  const NormalMap normals = normals_from_z(shown.z, cam, testdata::pool());
  Selection all{cam.width, cam.height, Mask(std::size_t(cam.width) * cam.height, 1)};
  Hits hits = *classify_against(testdata::pool(), w.state, list, view, all, kDefaultTolerance,
                                shown.z, true);
  Light light;
  light.direction = glm::normalize(glm::dvec3(0.3, 1.0, 0.6));
  light.brightness = 0.7, light.exponent = 3;
  for (bool diffuse : {false, true}) {
    light.color = diffuse ? glm::vec3(0.f) : glm::vec3(0.9f, 0.5f, 0.2f);
    Workspace lit = w;
    ASSERT_TRUE(apply_light(lit.state, hits, list, normals.n, light));
    RenderSettings point;
    point.mode = RenderMode::kPoint;
    const Image after =
        render_scene(testdata::context(), lit.scenes, lit.state, cam, point, {})->result.color;
    const Image base =
        render_scene(testdata::context(), w.scenes, w.state, cam, point, {})->result.color;
    // On the ground (y = 0, normal +y) and the back wall (z = -6, normal +z), away from other
    // objects (the 3x3 neighbourhood all on the same object).
    double worst = 0;
    std::size_t checked = 0;
    for (int j = 1; j + 1 < cam.height; ++j) {
      for (int i = 1; i + 1 < cam.width; ++i) {
        auto object = [&](int x, int y) {
          auto h = testdata::trace(cam.eyep, cam.ray(x + 0.5, y + 0.5));
          return h ? h->object : -1;
        };
        const int o = object(i, j);
        if (o != 0 && o != 1) continue;
        bool same = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) same = same && object(i + dx, j + dy) == o;
        if (!same) continue;
        const glm::dvec3 n = o == 0 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
        const double nd = glm::dot(n, light.direction);
        const double f = light.brightness * (nd > 0 ? std::pow(nd, light.exponent) : 0.0);
        const std::size_t p = 4 * (std::size_t(j) * cam.width + i);
        for (int c = 0; c < 3; ++c) {
          const double l = diffuse ? base.pixels[p + c] : light.color[c];
          worst = std::max(worst, std::abs(after.pixels[p + c] - base.pixels[p + c] - f * l));
        }
        ++checked;
      }
    }
    std::printf("%s light: %zu plane pixels, largest error vs w (n.d)^e %s: %.2g\n",
                diffuse ? "black (diffuse)" : "colored", checked, diffuse ? "c" : "l", worst);
    EXPECT_GT(checked, 5000u);
    EXPECT_LE(worst, 1e-5);
    // Add then subtract: every pixel's color is back within 1e-5.
    Light minus = light;
    minus.subtract = true;
    if (!diffuse) {
      ASSERT_TRUE(apply_light(lit.state, hits, list, normals.n, minus));
      const Image back =
          render_scene(testdata::context(), lit.scenes, lit.state, cam, point, {})->result.color;
      double err = 0;
      for (std::size_t k = 0; k < back.pixels.size(); ++k)
        err = std::max(err, double(std::abs(back.pixels[k] - base.pixels[k])));
      std::printf("add then subtract: largest change %.2g\n", err);
      EXPECT_LE(err, 1e-5);
    }
  }
}

}  // namespace
}  // namespace ibr
