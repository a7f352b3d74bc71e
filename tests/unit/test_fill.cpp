// ibr-fill (edit/fill.hpp, docs/design.md §6.11) on ibr-synth's dining room, whose ground truth
// can leave objects out: the teapot is cut from every reference (--whole, from its
// ground-truth mask in ref0's view), the cut filled, and renders of the region the teapot
// covered compared with the room rendered without it — in every reference frame and in novel
// views; the same filled point seen from two references agrees; deleting the fill layer gives
// back the cut state's render byte for byte; the bytes never depend on the thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/fill.hpp"
#include "edit/layers.hpp"
#include "pipeline/scene_render.hpp"
#include "state/surface.hpp"
#include "support/region_score.hpp"
#include "support/room.hpp"
#include "support/scratch.hpp"
#include "support/test_context.hpp"
#include "synth/raster.hpp"
#include "warp/warp.hpp"

namespace ibr {
namespace {

using testdata::Room;

using testdata::region_psnr;

// ibr-render's default render (triangles, near holes filled from the background side).
Image render_state(const Room& room, const State& state, const Camera& view) {
  RenderSettings rs;
  rs.fill_holes = HoleFill::kNear;
  auto r = render_scene(testdata::context(), room.scene, state, view, rs, {});
  EXPECT_TRUE(r) << r.error().message;
  return r->result.color;
}

// A view between two references' eyes, looking where the first looks.
Camera between(const Camera& a, const Camera& b) {
  Camera c = a;
  c.eyep = 0.5 * (a.eyep + b.eyep);
  return c;
}

class Fill : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    gl_ = gl::create_context()->release();
    room_ = new Room(testdata::make_room(testdata::scratch("fill"), synth::Layout::kArc, 5, *gl_));
    const State start = initial_state(room_->scene);
    teapot_ = testdata::object_id(*room_, "teapot");
    cut_ =
        new State(testdata::cut_object(*room_, start, start.views[0], teapot_, true, false, *gl_));
    without_ = new synth::Scene(room_->truth);
    EXPECT_TRUE(synth::remove_object(*without_, "teapot"));
  }
  // The region the teapot covers in `view`, and the room seen there without it.
  static std::vector<std::uint8_t> region(const Camera& view) {
    const Image ids = synth::rasterize(room_->truth, view, *gl_)->object;
    std::vector<std::uint8_t> r(ids.pixels.size());
    for (std::size_t p = 0; p < r.size(); ++p) r[p] = ids.pixels[p] == teapot_;
    return r;
  }
  static Image truth(const Camera& view) { return synth::rasterize(*without_, view, *gl_)->color; }
  // Of `region` in `view`, the pixels whose surface without the teapot some reference other
  // than `own` photographed.
  static std::vector<std::uint8_t> seen_part(const Camera& view,
                                             const std::vector<std::uint8_t>& region, int own) {
    std::vector<Camera> refs;
    std::vector<Image> ref_z;
    for (const ComponentInfo& c : room_->scene.components) {
      refs.push_back(c.camera);
      ref_z.push_back(synth::rasterize(room_->truth, c.camera, *gl_)->z);
    }
    return testdata::seen_by_references(view, synth::rasterize(*without_, view, *gl_)->z, region,
                                        refs, ref_z, own);
  }
  static State filled(const FillOptions& o, FillStats* stats = nullptr) {
    State s = *cut_;
    auto f = fill_removal(testdata::context(), std::span(&room_->scene, 1), s, o);
    EXPECT_TRUE(f) << f.error().message;
    if (f && stats) *stats = *f;
    return s;
  }
  static gl::Context* gl_;
  static Room* room_;
  static State* cut_;
  static synth::Scene* without_;
  static float teapot_;
};
gl::Context* Fill::gl_ = nullptr;
Room* Fill::room_ = nullptr;
State* Fill::cut_ = nullptr;
synth::Scene* Fill::without_ = nullptr;
float Fill::teapot_ = 0;

// PSNR in the teapot's region, cut only / real pixels only / full fill, in each reference frame
// and in two views between references; the part of the region some other reference saw.
// Measured (8-bit sRGB; cut / real only / fill / seen part of the fill): ref0 24.3 / 21.2 /
// 33.0 / 34.7, ref1 22.7 / 23.4 / 30.8 / 31.8, ref2 11.9 / 11.8 / 26.8 / 33.9, ref3 12.7 /
// 12.7 / 20.7 / 32.9, ref4 19.8 / 19.2 / 27.5 / 30.9; novel 22.4 / 21.6 / 28.2 / 28.4 and 19.4
// / 18.8 / 29.2 / 29.9. The first version (a membrane over the whole hole, and real pixels
// wherever farther than the teapot: the floor under the table showed through its footprint)
// gave 25.4, 24.9, 18.9, 17.5, 20.0 and 23.7, 22.0.
TEST_F(Fill, RevealedSurfaceMatchesTheRoomWithoutTheObject) {
  FillStats real_stats, full_stats;
  FillOptions real_only;
  real_only.inpaint = false;
  const State real = filled(real_only, &real_stats), full = filled({}, &full_stats);
  std::printf(
      "removed %llu: real %llu, carried %llu, inpainted %llu, left %llu (real only: left "
      "%llu)\n",
      (unsigned long long)full_stats.removed, (unsigned long long)full_stats.from_references,
      (unsigned long long)full_stats.carried, (unsigned long long)full_stats.inpainted,
      (unsigned long long)full_stats.left, (unsigned long long)real_stats.left);
  EXPECT_EQ(full_stats.left, 0u);
  EXPECT_EQ(full_stats.removed, real_stats.removed);
  EXPECT_GT(full_stats.from_references, full_stats.removed / 2);
  std::vector<Camera> views;
  for (const ComponentInfo& c : room_->scene.components) views.push_back(c.camera);
  views.push_back(between(views[0], views[1]));
  views.push_back(between(views[2], views[3]));
  for (std::size_t v = 0; v < views.size(); ++v) {
    const std::vector<std::uint8_t> r = region(views[v]);
    const Image want = truth(views[v]);
    const Image got_full = render_state(*room_, full, views[v]);
    const Image got_real = render_state(*room_, real, views[v]);
    const std::vector<std::uint8_t> seen = seen_part(views[v], r, v < 5 ? int(v) : -1);
    const double cut = region_psnr(render_state(*room_, *cut_, views[v]), want, r);
    const double db_real = region_psnr(got_real, want, r), db_full = region_psnr(got_full, want, r);
    const double db_seen = region_psnr(got_full, want, seen);
    std::printf("view %zu (%s): cut %.2f dB, real only %.2f dB, fill %.2f dB, seen part %.2f dB\n",
                v, v < 5 ? "reference" : "novel", cut, db_real, db_full, db_seen);
    // Not met in ref3's frame (20.7 dB): the floor beyond the table's far edge, behind the
    // teapot, which no reference saw; the rows there end on the table on both sides, so it is
    // filled as table (docs/performance.md, "Filling a removal").
    EXPECT_GE(db_full, v == 3 ? 20.0 : 24.0) << v;
    EXPECT_GE(db_seen, 28.0) << v;
    EXPECT_GT(db_full, cut) << v;
  }
}

// The same on captured depth: the room with ibr-synth's mvs noise (0.25% of z, flying pixels
// and holes at edges), fused and packed. Measured (cut / fill): ref0-ref4 24.2 / 27.9, 21.8 /
// 24.7, 14.1 / 24.4, 16.1 / 19.1, 19.6 / 24.7; novel 21.7 / 24.3 and 19.7 / 24.7 dB. Below
// exact depth's in every view (docs/performance.md, "Filling a removal").
TEST_F(Fill, CapturedDepthFillsTheRemovalToo) {
  const Room noisy =
      testdata::make_room(testdata::scratch("fill_mvs"), synth::Layout::kArc, 5, *gl_, "mvs");
  const State start = initial_state(noisy.scene);
  State cut = testdata::cut_object(noisy, start, start.views[0], teapot_, true, false, *gl_);
  State full = cut;
  auto f = fill_removal(testdata::context(), std::span(&noisy.scene, 1), full, {});
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->left, 0u);
  std::vector<Camera> views;
  for (const ComponentInfo& c : noisy.scene.components) views.push_back(c.camera);
  views.push_back(between(views[0], views[1]));
  views.push_back(between(views[2], views[3]));
  for (std::size_t v = 0; v < views.size(); ++v) {
    const std::vector<std::uint8_t> r = region(views[v]);
    const Image want = truth(views[v]);
    const double db_cut = region_psnr(render_state(noisy, cut, views[v]), want, r);
    const double db_full = region_psnr(render_state(noisy, full, views[v]), want, r);
    std::printf("mvs view %zu: cut %.2f dB, fill %.2f dB\n", v, db_cut, db_full);
    EXPECT_GE(db_full, db_cut + 2.0) << v;
    EXPECT_GE(db_full, 18.5) << v;
  }
}

// A filled pixel of ref0 that ref1 also filled: ref1's fill at the point's projection, where
// it lies at the same depth, has the same color (the inpainting is carried, not redone).
TEST_F(Fill, TheSameFilledPointAgreesFromTwoReferences) {
  const State full = filled({});
  const Sublayer& sub = full.layers.back().sublayers[0];
  const auto colors = [&](std::size_t c) {
    const ComponentRef& cr = full.components[c];
    return *decode_surface(sub.surface.at(std::uint32_t(c)), cr.width, cr.height);
  };
  const Camera& a = room_->scene.components[0].camera;
  const Surface surface_a = colors(0);
  std::size_t compared = 0;
  double worst = 0, sum = 0;
  for (std::size_t c = 1; c < full.components.size(); ++c) {
    if (!sub.surface.count(std::uint32_t(c))) continue;
    const Camera& b = room_->scene.components[c].camera;
    const Surface surface_b = colors(c);
    for (std::size_t p = 0; p < surface_a.on.size(); ++p) {
      if (!surface_a.on[p]) continue;
      const glm::dvec3 x = world_point(a, pixel_center(int(p % a.width)),
                                       pixel_center(int(p / a.width)), surface_a.disparity[p]);
      const Projected q = project(b, x);
      const int i = int(std::floor(q.x)), j = int(std::floor(q.y));
      if (!q.in_front || i < 0 || j < 0 || i >= b.width || j >= b.height) continue;
      const std::size_t at = std::size_t(j) * b.width + i;
      if (!surface_b.on[at] || std::abs(1.0 / surface_b.disparity[at] - q.z) > 0.005 * q.z)
        continue;
      const glm::vec3 d = glm::abs(surface_a.color[p] - surface_b.color[at]);
      const double e = std::max({d.r, d.g, d.b});
      worst = std::max(worst, e), sum += e, ++compared;
    }
  }
  std::printf(
      "%zu points filled in ref0 and another reference: mean color difference %.4f, "
      "worst %.4f\n",
      compared, compared ? sum / double(compared) : 0.0, worst);
  EXPECT_GT(compared, 100u);
  EXPECT_LE(sum / double(compared), 0.03);  // measured 0.0091
}

// The fill is a layer like any other: without it, the cut state's render, byte for byte; the
// state round-trips as version 2 and a state without fills stays version 1.
TEST_F(Fill, DeletingTheFillLayerGivesBackTheCut) {
  State full = filled({});
  ASSERT_EQ(full.layers.size(), cut_->layers.size() + 1);
  EXPECT_EQ(full.layers.back().name, "fill");
  EXPECT_EQ(full.active_layer, cut_->active_layer);
  const Camera view = between(room_->scene.components[0].camera, room_->scene.components[1].camera);
  const Image with = render_state(*room_, full, view);
  ASSERT_TRUE(delete_layer(full, std::uint32_t(full.layers.size() - 1)));
  EXPECT_EQ(render_state(*room_, full, view).pixels, render_state(*room_, *cut_, view).pixels);
  EXPECT_NE(with.pixels, render_state(*room_, *cut_, view).pixels);
  EXPECT_EQ(state_to_json(*cut_)["ibr_state"], 1);
  // The layer's centroid (ibr-layer's pivot) is the fill's surface, behind where the teapot
  // stood: farther from ref0's eye than the teapot's own pixels, pasted back as a layer.
  State both = *cut_;
  ASSERT_TRUE(fill_removal(testdata::context(), std::span(&room_->scene, 1), both, {}));
  ASSERT_TRUE(apply_paste(both, "teapot"));
  const glm::dvec3 eye = room_->scene.components[0].camera.eyep;
  const auto centroid = [&](std::uint32_t l) {
    return *layer_centroid(std::span(&room_->scene, 1), both, l);
  };
  EXPECT_GT(glm::distance(centroid(1), eye), glm::distance(centroid(2), eye) + 0.05);
  const State again = filled({});
  const Json j = state_to_json(again);
  EXPECT_EQ(j["ibr_state"], 2);
  const State back = *state_from_json(j, "fill", room_->scene);
  EXPECT_EQ(state_to_json(back).dump(), j.dump());
  // A second fill after it has nothing left to fill.
  State twice = again;
  auto second = fill_removal(testdata::context(), std::span(&room_->scene, 1), twice, {});
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("nothing to fill"), std::string::npos);
}

// The same state at 1 and 4 threads: the same bytes.
TEST_F(Fill, SameBytesAtAnyThreadCount) {
  std::string bytes[2];
  for (int k = 0; k < 2; ++k) {
    RenderContextOptions o;
    o.threads = k == 0 ? 1 : 4;
    RenderContext ctx(o);
    State s = *cut_;
    ASSERT_TRUE(fill_removal(ctx, std::span(&room_->scene, 1), s, {}));
    bytes[k] = state_to_json(s).dump();
  }
  EXPECT_EQ(bytes[0], bytes[1]);
}

// A selection over the filled region on the active fill layer hits each reference's filled
// pixels where they lie, whether the view's draw list draws that reference (its surfaced data)
// or not (its depth read from its file, the fill's disparities laid over it): the hits of a
// list of one reference match those of a list of all of them.
TEST_F(Fill, ASelectionHitsTheFillInReferencesTheViewDoesNotDraw) {
  State s = filled({});
  s.active_layer = std::uint32_t(s.layers.size() - 1);
  const DisplayView& view = s.views[0];
  const std::vector<std::uint8_t> in = region(view.camera);
  Selection sel{view.camera.width, view.camera.height, in};
  std::vector<Hits> hits;
  for (const int count : {1, int(s.components.size())}) {
    DrawSelection select{view.camera, {ReferenceChoice::Kind::kCount, count, {}}};
    auto list = load_draw_list(testdata::context().pool(), room_->scene, s, {}, &select);
    ASSERT_TRUE(list) << list.error().message;
    auto h = classify(testdata::context(), s, *list, view, sel, 0.01);
    ASSERT_TRUE(h) << h.error().message;
    hits.push_back(std::move(*h));
  }
  std::size_t compared = 0;
  for (std::size_t c = 0; c < s.components.size(); ++c) {
    const Mask& one = hits[0].masks[0][c];
    const Mask& all = hits[1].masks[0][c];
    std::size_t n_one = 0, n_all = 0, both = 0;
    for (std::size_t p = 0; p < all.size(); ++p) n_all += all[p] != 0;
    for (std::size_t p = 0; p < one.size(); ++p) {
      n_one += one[p] != 0;
      both += one[p] && !all.empty() && all[p];
    }
    if (n_all == 0) continue;
    ++compared;
    std::printf(
        "ref%zu: %zu filled pixels hit with every reference drawn, %zu with one (%zu both)\n", c,
        n_all, n_one, both);
    EXPECT_GE(double(both), 0.97 * double(n_all)) << "ref" << c;
    EXPECT_LE(double(n_one), 1.03 * double(n_all)) << "ref" << c;
  }
  EXPECT_GE(compared, 4u);  // the selection reaches the fill of most references
}

}  // namespace
}  // namespace ibr
