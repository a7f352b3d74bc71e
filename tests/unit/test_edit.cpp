// Editing I on ibr-synth ground truth: cutting a plate with its ground-truth mask as the
// selection, cut-then-paste leaving the render unchanged, and the state staying small.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "camera/framing.hpp"
#include "camera/motion.hpp"
#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/layers.hpp"
#include "pipeline/scene_render.hpp"
#include "raster/scissors.hpp"
#include "support/scratch.hpp"
#include "support/skin_score.hpp"
#include "support/test_context.hpp"
#include "synth/raster.hpp"
#include "synth/write.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

class EditTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = testdata::scratch("edit/dining");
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
  // What the plate's ground-truth mask in `view` hits in `state`'s active layer.
  static Result<Hits> plate_hits(const State& state, const DisplayView& view) {
    return classify(testdata::context(), state, *load_draw_list(testdata::pool(), *scene_, state),
                    view, plate_selection(view.camera), kDefaultTolerance);
  }
  // Calls f(c, p, hit, x, y, disp) for every valid pixel p of references c >= `first`, warped
  // into `view` (x, y, disp there); `hit`: whether hits->masks[0][c] has it.
  template <class F>
  static void for_each_reference_pixel(const Hits& hits, const Camera& view, std::size_t first,
                                       F&& f) {
    for (std::size_t c = first; c < scene_->components.size(); ++c) {
      const ComponentInfo& info = scene_->components[c];
      ComponentData d = *load_component(info);
      const Mask& hit = hits.masks[0][c];
      const glm::dmat4 A = warp_matrix(info.camera, glm::dmat4(1.0), view);
      for_each_warped_pixel(A, d.disparity, 0, d.disparity.height,
                            [&](int i, int j, double x, double y, double disp) {
                              const std::size_t p = std::size_t(j) * d.disparity.width + i;
                              f(c, p, !hit.empty() && hit[p], x, y, disp);
                            });
    }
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
  auto hits = plate_hits(state, view);
  ASSERT_TRUE(hits) << hits.error().message;
  // Which reference pixels of the plate the view sees: warped, they land on a plate pixel of
  // the view's ground truth at its depth.
  synth::Raster gt = *synth::rasterize(*synth_, view.camera, *context_);
  std::uint64_t plate_visible = 0, plate_hit = 0, other = 0, other_hit = 0;
  for_each_reference_pixel(
      *hits, view.camera, 0,
      [&](std::size_t c, std::size_t p, bool h, double x, double y, double disp) {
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
  std::printf("plate: %llu of %llu visible reference pixels hit; others: %llu of %llu\n",
              (unsigned long long)plate_hit, (unsigned long long)plate_visible,
              (unsigned long long)other_hit, (unsigned long long)other);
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
  auto r = render_scene(testdata::context(), *scene_, state, other_view, s, {});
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

// The ghost at silhouettes: an object's exact mask in ref0's view must take, from the other
// references, that object's pixels the view sees and (almost) no background pixels. The
// slope term of the tolerance once spanned the depth jump at every silhouette pixel, so the
// background behind the object's outline was taken too (3.2-18% of the object's pixels here).
TEST_F(EditTest, ExactMaskCutTakesNoBackgroundAtSilhouettes) {
  State state = initial_state(*scene_);
  const DisplayView& view = state.views[0];  // ref0's camera
  const DrawList list = *load_draw_list(testdata::pool(), *scene_, state);
  synth::Raster gt = *synth::rasterize(*synth_, view.camera, *context_);
  std::uint64_t all_object = 0, all_background = 0;
  for (const char* name : {"plate0", "cup", "vase", "teapot", "chair0", "table"}) {
    float id = 0;
    for (const synth::Object& o : synth_->objects) id = o.name == name ? o.id : id;
    ASSERT_GT(id, 0.f) << name;
    Selection sel{view.camera.width, view.camera.height,
                  std::vector<std::uint8_t>(std::size_t(view.camera.width) * view.camera.height)};
    std::size_t selected = 0;
    for (std::size_t p = 0; p < sel.selected.size(); ++p)
      selected += sel.selected[p] = gt.object.pixels[p] == id;
    ASSERT_GT(selected, 100u) << name;
    auto hits = classify(testdata::context(), state, list, view, sel, kDefaultTolerance);
    ASSERT_TRUE(hits) << hits.error().message;
    // In the other references: object pixels taken, background pixels taken, and the object
    // pixels the view sees (they land on the object in its ground truth, at its depth).
    std::uint64_t object_taken = 0, background_taken = 0, object_visible = 0, visible_taken = 0;
    for_each_reference_pixel(
        *hits, view.camera, 1,
        [&](std::size_t c, std::size_t p, bool h, double x, double y, double disp) {
          const bool object = objects_[c].pixels[p] == id;
          object_taken += h && object;
          background_taken += h && !object;
          if (!object || !(x >= 0 && x < view.camera.width && y >= 0 && y < view.camera.height))
            return;
          const float z = gt.z.at(int(x), int(y));
          if (gt.object.at(int(x), int(y)) != id || std::abs(1.0 / disp - z) > 0.01 * z) return;
          ++object_visible;
          visible_taken += h;
        });
    std::printf(
        "%s: other references: %llu object pixels taken, %llu background (%.2f%%); "
        "%llu of %llu visible object pixels taken (%.2f%% left)\n",
        name, (unsigned long long)object_taken, (unsigned long long)background_taken,
        100.0 * double(background_taken) / double(std::max<std::uint64_t>(object_taken, 1)),
        (unsigned long long)visible_taken, (unsigned long long)object_visible,
        100.0 * (1.0 - double(visible_taken) / double(std::max<std::uint64_t>(object_visible, 1))));
    // What remains taken is where the object rests on another (the table at the cup's foot:
    // the same depth, which no depth test tells apart): at most 1% over all, 1.5% for the
    // smallest object (the cup, 4 table pixels of 278 when measured).
    EXPECT_GT(object_visible, 100u) << name;
    EXPECT_LE(double(background_taken), 0.015 * double(object_taken)) << name;
    EXPECT_GE(double(visible_taken), 0.99 * double(object_visible)) << name;
    all_object += object_taken, all_background += background_taken;
  }
  EXPECT_LE(double(all_background), 0.01 * double(all_object));
}

TEST_F(EditTest, CutThenPasteRendersTheSameBytes) {
  State state = initial_state(*scene_);
  const DisplayView& view = state.views[0];
  auto hits = plate_hits(state, view);
  ASSERT_TRUE(hits);
  State cut = state;
  apply_cut(cut, *hits, {});
  ASSERT_TRUE(apply_paste(cut, ""));
  EXPECT_EQ(cut.layers.size(), 2u);
  EXPECT_EQ(cut.active_layer, 1u);
  Camera other_view =
      *camera_from_look_at({{-0.5, 1.5, 1.7}, {0, 0.8, -0.5}, {0, 1, 0}, 55.0}, 320, 240);
  RenderSettings s;
  auto before = render_scene(testdata::context(), *scene_, state, other_view, s, {});
  auto after = render_scene(testdata::context(), *scene_, cut, other_view, s, {});
  ASSERT_TRUE(before && after);
  // Same transform: the two layers' masks of a component are drawn as one mesh (their union).
  EXPECT_EQ(before->result.color.pixels, after->result.color.pixels);
  // And after combining the two layers into one.
  ASSERT_TRUE(combine_layers(cut, {0, 1}));
  auto combined = render_scene(testdata::context(), *scene_, cut, other_view, s, {});
  ASSERT_TRUE(combined);
  EXPECT_EQ(before->result.color.pixels, combined->result.color.pixels);
  // Pasting an empty clipboard is refused.
  State fresh = initial_state(*scene_);
  EXPECT_NE(apply_paste(fresh, "").error().message.find("clipboard is empty"), std::string::npos);
}

TEST_F(EditTest, CopyKeepsThePixelsAndMoreAddsToTheClipboard) {
  State state = initial_state(*scene_);
  const DisplayView& view = state.views[0];
  auto hits = plate_hits(state, view);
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

TEST_F(EditTest, PasteThenMoveLandsWherePredictedInTwoViews) {
  State state = initial_state(*scene_);
  auto hits = plate_hits(state, state.views[0]);
  ASSERT_TRUE(hits);
  apply_cut(state, *hits, {});
  ASSERT_TRUE(apply_paste(state, "plate"));
  // Lift the plate 0.15 m (up = -y in the view's camera axes) and slide it 0.1 m right.
  const glm::dmat4 motion = translation_in_camera(state.views[0].camera, {0.1, -0.15, 0.0});
  transform_layer(state, state.active_layer, motion);
  for (const Camera& view :
       {state.views[0].camera,
        *camera_from_look_at({{-0.7, 1.5, 1.6}, {0, 0.8, -0.5}, {0, 1, 0}, 50.0}, 320, 240)}) {
    RenderSettings s;
    s.aovs.component = s.aovs.source = s.aovs.layer = true;
    auto r = render_scene(testdata::context(), *scene_, state, view, s, {});
    ASSERT_TRUE(r);
    glm::dvec2 measured(0.0), predicted(0.0);
    std::size_t n = 0;
    std::vector<ComponentData> data;
    for (const ComponentInfo& c : scene_->components) data.push_back(*load_component(c));
    for (int j = 0; j < view.height; ++j) {
      for (int i = 0; i < view.width; ++i) {
        const std::uint32_t* id = &r->result.ids[4 * (std::size_t(j) * view.width + i)];
        if (id[2] != state.active_layer) continue;
        const ComponentInfo& info = scene_->components[id[0]];
        const int w = info.camera.width;
        const glm::dvec3 x =
            world_point(info.camera, pixel_center(int(id[1] % w)), pixel_center(int(id[1] / w)),
                        data[id[0]].disparity.pixels[id[1]]);
        const Projected p = project(view, glm::dvec3(motion * glm::dvec4(x, 1.0)));
        measured += glm::dvec2(i + 0.5, j + 0.5);
        predicted += glm::dvec2(p.x, p.y);
        ++n;
      }
    }
    ASSERT_GT(n, 200u);
    EXPECT_LT(glm::length(measured / double(n) - predicted / double(n)), 0.5);
  }
}

// The default Threshold lever removes >= 90% of skins (quads spanning two objects across a
// depth jump) and <= 1% of single-object quads (scripts' bench-skins table: 100% and 0.39%
// on the 5-view dining room).
TEST_F(EditTest, DefaultSkinThresholdRemovesSkinsNotSurfaces) {
  auto list = load_draw_list(testdata::pool(), *scene_, initial_state(*scene_));
  ASSERT_TRUE(list);
  const testdata::SkinScore s =
      testdata::score_skin_test(list->items, objects_, kDefaultSkinThreshold);
  ASSERT_GT(s.skins, 1000u);
  EXPECT_GE(double(s.skins_removed), 0.90 * double(s.skins));
  EXPECT_LE(double(s.surfaces_removed), 0.01 * double(s.surfaces));
}

// Intelligent scissors with 8 seeds on the plate's outline in the rendered view: IoU with the
// ground-truth mask >= 0.9.
TEST_F(EditTest, ScissorsOnAPlateOutlineMatchTheGroundTruth) {
  State state = initial_state(*scene_);
  // The view at 640x480 (the references are 320x240): the plate spans ~1800 pixels.
  const Camera view = *resized(state.views[0].camera, 640, 480);
  RenderSettings s;
  auto r = render_scene(testdata::context(), *scene_, state, view, s, {});
  ASSERT_TRUE(r);
  const Selection truth = plate_selection(view);
  // Seeds: the outermost truth pixel in 8 directions from its centroid.
  double cx = 0, cy = 0;
  for (std::size_t p = 0; p < truth.selected.size(); ++p) {
    if (truth.selected[p]) cx += p % view.width + 0.5, cy += p / view.width + 0.5;
  }
  cx /= double(truth.count()), cy /= double(truth.count());
  std::vector<double> seeds;
  for (int k = 0; k < 8; ++k) {
    const double a = k * 3.14159265358979323846 / 4;
    double best_x = cx, best_y = cy;
    for (double t = 0; t < 200; t += 0.25) {
      const double x = cx + t * std::cos(a), y = cy + t * std::sin(a);
      if (x < 0 || y < 0 || x >= view.width || y >= view.height) break;
      if (truth.selected[std::size_t(int(y)) * view.width + int(x)]) best_x = x, best_y = y;
    }
    seeds.push_back(best_x), seeds.push_back(best_y);
  }
  Selection sel{view.width, view.height, std::vector<std::uint8_t>(truth.selected.size(), 0)};
  add_scissors(sel, r->result.color, seeds);
  std::size_t inter = 0, uni = 0;
  for (std::size_t p = 0; p < sel.selected.size(); ++p) {
    inter += sel.selected[p] && truth.selected[p];
    uni += sel.selected[p] || truth.selected[p];
  }
  std::printf("scissors IoU %.3f (%zu pixels)\n", double(inter) / double(uni), truth.count());
  EXPECT_GE(double(inter) / double(uni), 0.9);
}

// --more from a second view takes what the first could not see: afterwards, renders of the
// active layer from 8 views around the table show no pixel of the plate.
TEST_F(EditTest, MoreFromASecondViewLeavesNothingOfThePlate) {
  State state = initial_state(*scene_);
  // View "edge" sees only the left part of the plate (the rest is off its right border; the
  // plate is near x = 230 in the main view); "main" sees the whole plate.
  const Camera main = state.views[0].camera;
  state.views[0] = {"edge", *magnified(main, 230 - 150, 120, 1.0, 320, 240)};
  state.views.push_back({"main", main});
  for (const DisplayView& v : state.views) {
    // The plate's mask grown by one pixel, as a person's lasso would be: the rim's reference
    // pixels land just outside the ground-truth mask.
    Selection sel = plate_selection(v.camera), grown = sel;
    for (int j = 0; j < sel.height; ++j) {
      for (int i = 0; i < sel.width; ++i) {
        for (int dj = -1; dj <= 1; ++dj) {
          for (int di = -1; di <= 1; ++di) {
            const int x = i + di, y = j + dj;
            if (x >= 0 && x < sel.width && y >= 0 && y < sel.height &&
                sel.selected[std::size_t(y) * sel.width + x]) {
              grown.selected[std::size_t(j) * sel.width + i] = 1;
            }
          }
        }
      }
    }
    auto hits =
        classify(testdata::context(), state, *load_draw_list(testdata::pool(), *scene_, state), v,
                 grown, kDefaultTolerance);
    ASSERT_TRUE(hits);
    apply_cut(state, *hits, {false, true});
  }
  // The control: what is not the plate stays in the layer (a cut emptying the layer would
  // leave no plate pixel either). Reference pixels of other objects still on: >= 99%.
  std::uint64_t others = 0, others_on = 0;
  for (std::size_t c = 0; c < scene_->components.size(); ++c) {
    const Mask on =
        *decode_mask(state.layers[state.active_layer].sublayers[0].masks[c],
                     scene_->components[c].camera.width, scene_->components[c].camera.height);
    for (std::size_t p = 0; p < on.size(); ++p) {
      if (objects_[c].pixels[p] == plate_ || objects_[c].pixels[p] == 0) continue;
      ++others;
      others_on += on[p];
    }
  }
  EXPECT_GT(others, 100000u);
  EXPECT_GE(double(others_on), 0.99 * double(others)) << others_on << " of " << others;
  State uncut = initial_state(*scene_);
  std::size_t plate_pixels = 0, other_pixels = 0, other_pixels_uncut = 0;
  // (With the first view alone, plate pixels remain: checked when the test was written.)
  for (int k = 0; k < 8; ++k) {
    const double a = (-60.0 + 120.0 * k / 7) * 3.14159265358979323846 / 180;
    const Camera v = *camera_from_look_at(
        {{0.3 + 2.2 * std::sin(a), 1.3 + 0.1 * (k % 3), -0.5 + 2.2 * std::cos(a)},
         {0, 0.75, -0.5},
         {0, 1, 0},
         50.0},
        160, 120);
    RenderSettings s;
    s.aovs.component = s.aovs.source = true;
    auto r = render_scene(testdata::context(), *scene_, state, v, s, {});
    ASSERT_TRUE(r);
    auto before = render_scene(testdata::context(), *scene_, uncut, v, s, {});
    ASSERT_TRUE(before);
    for (std::size_t p = 0; p < r->result.ids.size() / 4; ++p) {
      const std::uint32_t comp = r->result.ids[4 * p], src = r->result.ids[4 * p + 1];
      if (comp != ~0u) plate_pixels += objects_[comp].pixels[src] == plate_;
      if (comp != ~0u) other_pixels += objects_[comp].pixels[src] != plate_;
      const std::uint32_t comp0 = before->result.ids[4 * p], src0 = before->result.ids[4 * p + 1];
      if (comp0 != ~0u) other_pixels_uncut += objects_[comp0].pixels[src0] != plate_;
    }
  }
  EXPECT_EQ(plate_pixels, 0u);
  // The renders still show the rest of the room: as many pixels of other objects as before
  // the cut, less what the plate covered of them (gaps, not filled) — at least 98%.
  std::printf("after the cut: %zu pixels of other objects in 8 views, %zu before\n", other_pixels,
              other_pixels_uncut);
  EXPECT_GE(double(other_pixels), 0.98 * double(other_pixels_uncut));
}

// docs/design.md §5.2 / the issue: a 4 x 1024^2 scene's state after a plate cut stays under 64 KB.
TEST(EditSize, PlateCutStateOfAFourMegapixelSceneIsSmall) {
  const fs::path dir = testdata::scratch("edit/dining1024");
  ASSERT_TRUE(synth::write_scene("dining", dir, 4, 1024, 1024));
  Scene scene = *load_scene(dir / "scene.json");
  synth::Scene truth = *synth::make_scene("dining");
  auto context = gl::create_context();
  ASSERT_TRUE(context);
  State state = initial_state(scene);
  EXPECT_LE(dump_json(state_to_json(state)).size(), 8192u);
  const Camera& view = state.views[0].camera;
  synth::Raster gt = *synth::rasterize(truth, view, **context);
  float plate = 0;
  for (const synth::Object& o : truth.objects) plate = o.name == "plate0" ? o.id : plate;
  Selection sel{view.width, view.height,
                std::vector<std::uint8_t>(std::size_t(view.width) * view.height)};
  for (std::size_t p = 0; p < sel.selected.size(); ++p)
    sel.selected[p] = gt.object.pixels[p] == plate;
  auto hits = classify(testdata::context(), state, *load_draw_list(testdata::pool(), scene, state),
                       state.views[0], sel, kDefaultTolerance);
  ASSERT_TRUE(hits);
  ASSERT_GT(hits->count, 10000u);
  apply_cut(state, *hits, {});
  const std::size_t bytes = dump_json(state_to_json(state)).size();
  std::printf("4 x 1024x1024 dining: %zu bytes after the plate cut (%llu pixels cut)\n", bytes,
              (unsigned long long)hits->count);
  EXPECT_LE(bytes, 65536u);
}

TEST(HandTool, ThousandSmallRotationsAndTheirInversesReturnToIdentity) {
  Camera cam = *camera_from_look_at({{0.3, 1.7, 2.0}, {0, 0.8, -0.5}, {0, 1, 0}, 55.0}, 320, 240);
  std::mt19937 rng(3);
  std::vector<glm::dmat4> steps;
  glm::dmat4 m(1.0);
  m[3] = glm::dvec4(1e5, -2.0, 3.0, 1.0);  // start far from the origin, as docs/design.md §8 asks
  const glm::dmat4 start = m;
  const char axes[3] = {'x', 'y', 'z'};
  for (int k = 0; k < 1000; ++k) {
    const char a = axes[rng() % 3];
    const double deg = (double(rng() % 2000) - 1000.0) / 1000.0;  // within +-1 degree
    const glm::dvec3 pivot(double(rng() % 100) / 10.0, 1.0, -0.5);
    steps.push_back(rotation_in_camera(cam, a, -deg, pivot));  // its inverse, applied later
    m = rotation_in_camera(cam, a, deg, pivot) * m;
  }
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) m = *it * m;
  double worst = 0;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r)
      worst = std::max(worst, std::abs(m[c][r] - start[c][r]) / (c == 3 && r == 0 ? 1e5 : 1.0));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(HandTool, ScaleAboutTheEyeLeavesTheViewUnchanged) {
  Camera cam = *camera_from_look_at({{0.3, 1.7, 2.0}, {0, 0.8, -0.5}, {0, 1, 0}, 55.0}, 320, 240);
  const glm::dmat4 s = scaling_about(2.5, cam.eyep);
  for (const glm::dvec3& x : {glm::dvec3(0, 0.7, -0.4), glm::dvec3(1, 0.2, -2)}) {
    const Projected a = project(cam, x), b = project(cam, glm::dvec3(s * glm::dvec4(x, 1.0)));
    EXPECT_NEAR(a.x, b.x, 1e-9);
    EXPECT_NEAR(a.y, b.y, 1e-9);
    EXPECT_NEAR(b.z, 2.5 * a.z, 1e-9);
  }
}

TEST(CameraTool, MotionsDoWhatTheySay) {
  const Camera c =
      *camera_from_look_at({{0.3, 1.7, 2.0}, {0, 0.8, -0.5}, {0, 1, 0}, 55.0}, 320, 240);
  const glm::dmat3 ax = camera_axes(c);
  EXPECT_LT(glm::length(panned(c, 0.5, -0.25).eyep - (c.eyep + 0.5 * ax[0] - 0.25 * ax[1])), 1e-12);
  EXPECT_LT(glm::length(dollied(c, 1.5).eyep - (c.eyep + 1.5 * ax[2])), 1e-12);
  // Orbiting keeps the pivot where the view sees it.
  const glm::dvec3 pivot(0.1, 0.7, -0.4);
  const Projected before = project(c, pivot), after = project(orbited(c, 25, -10, pivot), pivot);
  EXPECT_NEAR(before.x, after.x, 1e-9);
  EXPECT_NEAR(before.y, after.y, 1e-9);
  EXPECT_NEAR(before.z, after.z, 1e-9);
  // Looking at a point puts it at the image center (the principal point of this camera).
  const Camera l = *looking_at(c, {1.0, 0.2, -1.0});
  const Projected t = project(l, {1.0, 0.2, -1.0});
  EXPECT_NEAR(t.x, 160.0, 1e-9);
  EXPECT_NEAR(t.y, 120.0, 1e-9);
  EXPECT_FALSE(looking_at(c, c.eyep));
  // 36 spins of 10 degrees come back, and so do 36 twists.
  Camera s = c;
  for (int k = 0; k < 36; ++k) s = spun(s, 10.0);
  for (int k = 0; k < 36; ++k) s = twisted(s, 10.0);
  EXPECT_LT(glm::length(s.eyep - c.eyep), 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_LT(glm::length(s.P[k] - c.P[k]), 1e-12);
}

TEST(Layers, CombineDeleteRenameAndAddressing) {
  State s;
  s.layers = {{"a", {Sublayer{}}}, {"b", {Sublayer{}, Sublayer{}}}, {"c", {Sublayer{}}}};
  EXPECT_EQ(*find_layer(s, "1"), 1u);
  EXPECT_EQ(*find_layer(s, "c"), 2u);
  EXPECT_NE(find_layer(s, "7").error().message.find("layer 7 out of range (0..2)"),
            std::string::npos);
  EXPECT_FALSE(find_layer(s, "zz"));
  ASSERT_TRUE(combine_layers(s, {2, 0}));
  ASSERT_EQ(s.layers.size(), 2u);
  EXPECT_EQ(s.layers[1].name, "c");
  EXPECT_EQ(s.layers[1].sublayers.size(), 2u);
  EXPECT_EQ(s.active_layer, 1u);
  EXPECT_FALSE(combine_layers(s, {1, 1}));
  ASSERT_TRUE(rename_layer(s, 0, "plates"));
  EXPECT_FALSE(rename_layer(s, 0, "c"));
  ASSERT_TRUE(delete_layer(s, 0));
  EXPECT_EQ(s.active_layer, 0u);
  EXPECT_FALSE(delete_layer(s, 0));        // the only layer
  EXPECT_FALSE(rename_layer(s, 0, "12"));  // all digits would read as an index

  // The clipboard's source follows its layer through combine and delete.
  State t;
  t.layers = {{"a", {Sublayer{}}}, {"b", {Sublayer{}}}, {"c", {Sublayer{}}}, {"d", {Sublayer{}}}};
  t.clipboard = Clipboard{2, {}};
  ASSERT_TRUE(combine_layers(t, {0, 2}));  // c merged into a
  EXPECT_EQ(t.clipboard->source_layer, 0u);
  t.clipboard->source_layer = 2;    // d
  ASSERT_TRUE(delete_layer(t, 1));  // b goes: d moves from 2 to 1
  EXPECT_EQ(t.clipboard->source_layer, 1u);
  ASSERT_TRUE(delete_layer(t, 1));  // d itself goes
  EXPECT_EQ(t.clipboard->source_layer, 0u);
}

// The number and point syntax of --box, --ellipse, --polygon...: a trailing separator is
// refused (std::getline would drop it silently; fuzz target syntax).
TEST(SelectionSyntax, RefusesTrailingSeparators) {
  EXPECT_TRUE(parse_numbers("--box", "1,2,3,4", 4));
  for (const char* bad : {"1,2,3,4,", "1,2,3,", ",1,2,3", "1,,2,3", ""}) {
    auto r = parse_numbers("--box", bad, 4);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().message,
              std::string("--box: \"") + bad + "\" is not 4 comma-separated numbers");
  }
  EXPECT_TRUE(parse_points("--polygon", "0,0;4,0;4,3", 3));
  for (const char* bad : {"0,0;4,0;4,3;", "0,0;4,0;;4,3", ";0,0;4,0;4,3", "0,0;4,0;4,3,"}) {
    auto r = parse_points("--polygon", bad, 3);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().message,
              std::string("--polygon: \"") + bad + "\": expected \"x,y;x,y;...\"");
  }
}

}  // namespace
}  // namespace ibr
