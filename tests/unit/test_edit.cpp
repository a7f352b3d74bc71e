// Editing I on ibr-synth ground truth: cutting a plate with its ground-truth mask as the
// selection, cut-then-paste leaving the render unchanged, and the state staying small.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "render/scene_render.hpp"
#include "synth/raster.hpp"
#include "synth/write.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

class EditTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = "scratch/edit/dining";
    ASSERT_TRUE(synth::write_scene("dining", dir, 3, 320, 240));
    scene_ = new Scene(*load_scene(dir / "scene.json"));
    synth_ = new synth::Scene(*synth::make_scene("dining"));
    context_ = std::move(*gl::create_context());
    for (const ComponentInfo& c : scene_->components) {
      objects_.push_back(synth::rasterize(*synth_, c.camera, *context_)->object);
    }
    for (const synth::Object& o : synth_->objects) plate_ = o.name == "plate0" ? o.id : plate_;
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete synth_;
    context_.reset();
    objects_.clear();
  }
  // The ground-truth mask of the plate in `view`.
  static Selection plate_selection(const Camera& view) {
    synth::Raster gt = *synth::rasterize(*synth_, view, *context_);
    Selection s{view.width, view.height,
                std::vector<std::uint8_t>(std::size_t(view.width) * view.height)};
    for (std::size_t p = 0; p < s.selected.size(); ++p)
      s.selected[p] = gt.object.pixels[p] == plate_;
    return s;
  }
  static inline Scene* scene_ = nullptr;
  static inline synth::Scene* synth_ = nullptr;
  static inline std::unique_ptr<gl::Context> context_;
  static inline std::vector<Image> objects_;
  static inline float plate_ = 0;
};

TEST_F(EditTest, CuttingAPlateTakesThePlateAndNothingElse) {
  State state = initial_state(*scene_);
  const DisplayView& view = state.views[0];  // ref0's camera sees plate0 whole
  auto hits = classify(state, *load_draw_list(*scene_, state), view, plate_selection(view.camera),
                       kDefaultTolerance, context_.get());
  ASSERT_TRUE(hits) << hits.error().message;
  // Which reference pixels of the plate the view sees: warped, they land on a plate pixel of
  // the view's ground truth at its depth.
  synth::Raster gt = *synth::rasterize(*synth_, view.camera, *context_);
  std::uint64_t plate_visible = 0, plate_hit = 0, other = 0, other_hit = 0;
  for (std::size_t c = 0; c < scene_->components.size(); ++c) {
    const ComponentInfo& info = scene_->components[c];
    ComponentData d = *load_component(info);
    const Mask& hit = hits->masks[0][c];
    const glm::dmat4 A = warp_matrix(info.camera, glm::dmat4(1.0), view.camera);
    for_each_warped_pixel(
        A, d.disparity, 0, d.disparity.height, [&](int i, int j, double x, double y, double disp) {
          const std::size_t p = std::size_t(j) * d.disparity.width + i;
          const bool h = !hit.empty() && hit[p];
          if (objects_[c].pixels[p] != plate_) {
            ++other;
            other_hit += h;
            return;
          }
          if (!(x >= 0 && x < view.camera.width && y >= 0 && y < view.camera.height)) return;
          const float z = gt.z.at(int(x), int(y));
          if (gt.object.at(int(x), int(y)) != plate_ || std::abs(1.0 / disp - z) > 0.01 * z) return;
          ++plate_visible;
          plate_hit += h;
        });
  }
  EXPECT_GT(plate_visible, 500u);
  EXPECT_GE(double(plate_hit), 0.99 * double(plate_visible))
      << plate_hit << " of " << plate_visible;
  EXPECT_LE(double(other_hit), 0.001 * double(other)) << other_hit << " of " << other;

  // The cut leaves the active layer; renders from another view show none of the removed pixels.
  apply_cut(state, *hits, {});
  ASSERT_TRUE(state.clipboard);
  Camera other_view =
      *camera_from_look_at({{0.6, 1.6, 1.6}, {0, 0.8, -0.5}, {0, 1, 0}, 55.0}, 320, 240);
  RenderSettings s;
  s.aovs.component = s.aovs.source = true;
  auto r = render_scene(*scene_, state, other_view, s, {});
  ASSERT_TRUE(r);
  std::size_t from_removed = 0;
  for (std::size_t p = 0; p < r->result.ids.size() / 4; ++p) {
    const std::uint32_t comp = r->result.ids[4 * p], src = r->result.ids[4 * p + 1];
    if (comp == ~0u) continue;
    const Mask& hit = hits->masks[0][comp];
    from_removed += !hit.empty() && hit[src];
  }
  EXPECT_EQ(from_removed, 0u);
  // The state grows with the edit, not with the pixel count.
  EXPECT_LE(dump_json(state_to_json(state)).size(), 65536u);
}

TEST_F(EditTest, CutThenPasteRendersTheSameBytes) {
  State state = initial_state(*scene_);
  const DisplayView& view = state.views[0];
  auto hits = classify(state, *load_draw_list(*scene_, state), view, plate_selection(view.camera),
                       kDefaultTolerance, context_.get());
  ASSERT_TRUE(hits);
  State cut = state;
  apply_cut(cut, *hits, {});
  ASSERT_TRUE(apply_paste(cut, ""));
  EXPECT_EQ(cut.layers.size(), 2u);
  EXPECT_EQ(cut.active_layer, 1u);
  Camera other_view =
      *camera_from_look_at({{-0.5, 1.5, 1.7}, {0, 0.8, -0.5}, {0, 1, 0}, 55.0}, 320, 240);
  RenderSettings s;
  auto before = render_scene(*scene_, state, other_view, s, {});
  auto after = render_scene(*scene_, cut, other_view, s, {});
  ASSERT_TRUE(before && after);
  // Same transform: the two layers' masks of a component are drawn as one mesh (their union).
  EXPECT_EQ(before->result.color.pixels, after->result.color.pixels);
  // Pasting an empty clipboard is refused.
  State fresh = initial_state(*scene_);
  EXPECT_NE(apply_paste(fresh, "").error().message.find("clipboard is empty"), std::string::npos);
}

TEST_F(EditTest, CopyKeepsThePixelsAndMoreAddsToTheClipboard) {
  State state = initial_state(*scene_);
  const DisplayView& view = state.views[0];
  auto hits = classify(state, *load_draw_list(*scene_, state), view, plate_selection(view.camera),
                       kDefaultTolerance, context_.get());
  ASSERT_TRUE(hits);
  State copied = state;
  apply_cut(copied, *hits, {true, false});
  EXPECT_EQ(copied.layers[0].sublayers[0].masks, state.layers[0].sublayers[0].masks);
  ASSERT_TRUE(copied.clipboard);
  State twice = copied;
  apply_cut(twice, *hits, {true, true});
  // Adding the same hits again changes nothing (union).
  EXPECT_EQ(dump_json(state_to_json(twice)), dump_json(state_to_json(copied)));
}

}  // namespace
}  // namespace ibr
