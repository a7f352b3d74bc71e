// ibr-cut --whole (edit/grow.hpp, edit/take.hpp, docs/design.md §6.3 "Whole objects"), on
// ibr-synth's dining room, whose object ids are the ground truth: an object selected by its
// ground-truth mask in one view is taken from every reference (object pixels left per
// reference), its support keeps its pixels (other pixels taken per reference), and a second
// selection through the hole the cut opened takes nothing behind it (removal_zbuffer).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/file_io.hpp"
#include "edit/cut.hpp"
#include "edit/take.hpp"
#include "pipeline/scene_render.hpp"
#include "scene/pack.hpp"
#include "support/room.hpp"
#include "support/scratch.hpp"
#include "support/test_context.hpp"
#include "synth/depth_noise.hpp"
#include "synth/raster.hpp"
#include "synth/write.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

// Per reference: the object's pixels (with depth) and those still on in the active layer; the
// other pixels and those the clipboard took.
struct RefScore {
  std::uint64_t object = 0, left = 0, other = 0, wrong = 0;
  double left_fraction() const { return object ? double(left) / double(object) : 0.0; }
  double wrong_fraction() const { return other ? double(wrong) / double(other) : 0.0; }
};

using testdata::cut_object;
using testdata::make_room;
using testdata::object_id;
using testdata::Room;
using testdata::truth_selection;

std::vector<RefScore> score(const Room& room, const State& state, float id) {
  std::vector<RefScore> out;
  for (std::size_t c = 0; c < room.scene.components.size(); ++c) {
    const ComponentData d = *load_component(room.scene.components[c]);
    const ComponentRef& cr = state.components[c];
    const Mask on = *decode_mask(state.layers[0].sublayers[0].masks[c], cr.width, cr.height);
    RefScore s;
    for (std::size_t p = 0; p < on.size(); ++p) {
      if (!(d.disparity.pixels[p] > 0) || is_sky(d.disparity.pixels[p])) continue;
      const bool is_object = room.ids[c].pixels[p] == id;
      (is_object ? s.object : s.other) += 1;
      if (is_object && on[p]) ++s.left;
      if (!is_object && !on[p]) ++s.wrong;
    }
    out.push_back(s);
  }
  return out;
}

void print(const char* what, const std::vector<RefScore>& s) {
  std::printf("%-24s", what);
  for (const RefScore& r : s)
    std::printf(" | left %5.2f%% other %5.3f%%", 100 * r.left_fraction(), 100 * r.wrong_fraction());
  std::printf("\n");
}

class CutWhole : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    gl_ = gl::create_context()->release();
    room_ = new Room(make_room(testdata::scratch("cut_whole"), synth::Layout::kArc, 5, *gl_));
  }
  static gl::Context* gl_;
  static Room* room_;
};
gl::Context* CutWhole::gl_ = nullptr;
Room* CutWhole::room_ = nullptr;

// Each object selected by its ground-truth mask in one reference's view (640x480, 5 views).
// Measured, object left per reference with --whole (plain cut): from ref0's view teapot
// <= 0.08% (71%), plate0 <= 0.13% (4.3%), vase 0 (80%), cup <= 0.31% (44%); from ref3's,
// teapot <= 0.55% (64%), chair2 <= 0.70% (75%); other pixels taken <= 0.084% (the plain
// cut's own: the table the plate's outline hits). Without the guard views the plate's grow runs
// over the table (4% of it); without core pixels, over mixed outlines (1.2-4%); without the hue
// term the cup runs over the table.
TEST_F(CutWhole, OneSelectionTakesTheObjectFromEveryReference) {
  const State start = initial_state(room_->scene);
  struct Case {
    const char* name;
    std::size_t view;
    double left;
  };
  for (const Case& k : {Case{"teapot", 0, 0.01}, Case{"plate0", 0, 0.01}, Case{"vase", 0, 0.01},
                        Case{"cup", 0, 0.01}, Case{"teapot", 3, 0.01}, Case{"chair2", 3, 0.01}}) {
    const float id = object_id(*room_, k.name);
    const DisplayView view{"view", room_->scene.components[k.view].camera};
    const auto plain = score(*room_, cut_object(*room_, start, view, id, false, false, *gl_), id);
    const auto whole = score(*room_, cut_object(*room_, start, view, id, true, false, *gl_), id);
    const std::string what = std::string(k.name) + " from ref" + std::to_string(k.view);
    print((what + " plain").c_str(), plain);
    print((what + " whole").c_str(), whole);
    for (std::size_t c = 0; c < whole.size(); ++c) {
      if (whole[c].object < 200) continue;  // a sliver at the image's edge
      EXPECT_LE(whole[c].left_fraction(), k.left) << what << ": ref" << c;
      EXPECT_LE(whole[c].wrong_fraction(), 0.003) << what << ": ref" << c;
    }
  }
}

// The same on captured depth: the room with ibr-synth's mvs noise (sigma 0.25% of z, flying
// pixels and holes at edges), fused and packed. Measured, left per reference: teapot <= 0.45%,
// plate0 <= 0.31%, vase <= 0.70% (from ref0's view); other pixels taken <= 0.013%. (Not met
// there: the cup leaves up to 2.0%, rim pixels whose fused depth is the table's, which ref0's
// view shows on the table outside the selection; the teapot selected from ref3's view takes
// 0.5% of the others, the white plate next to it, which the noise joins to it.)
TEST_F(CutWhole, CapturedDepthTakesTheObjectFromEveryReference) {
  const Room noisy =
      make_room(testdata::scratch("cut_whole_mvs"), synth::Layout::kArc, 5, *gl_, "mvs");
  const State start = initial_state(noisy.scene);
  for (const char* name : {"teapot", "plate0", "vase"}) {
    const float id = object_id(noisy, name);
    const auto whole =
        score(noisy, cut_object(noisy, start, start.views[0], id, true, false, *gl_), id);
    print((std::string(name) + " mvs whole").c_str(), whole);
    for (std::size_t c = 0; c < whole.size(); ++c) {
      EXPECT_LE(whole[c].left_fraction(), 0.01) << name << ": ref" << c;
      EXPECT_LE(whole[c].wrong_fraction(), 0.003) << name << ": ref" << c;
    }
  }
}

// The README recipe: cut the teapot in one view, then select it again from another view with
// --more. The first cut leaves the teapot's back in the other references and opens a hole in
// the second view where the wall, floor and table behind show; the second selection must take
// the rest of the teapot and nothing behind it. Measured: <= 0.008% of each reference's
// other pixels (without removal_zbuffer: 0.33-0.62%, the wall and the table).
TEST_F(CutWhole, MoreThroughTheHoleTakesNothingBehindIt) {
  const State start = initial_state(room_->scene);
  const float id = object_id(*room_, "teapot");
  const State first = cut_object(*room_, start, start.views[0], id, false, false, *gl_);
  const DisplayView second{"ref3", room_->scene.components[3].camera};
  for (bool guard : {true, false}) {
    const DrawSelection best{second.camera, {}};
    const DrawList list = *load_draw_list(testdata::pool(), room_->scene, first, {}, &best);
    const RenderResult shown = *render_view(testdata::context(), first, list, second.camera);
    const Selection sel = truth_selection(*room_, second.camera, id, *gl_);
    TakeRequest request;
    request.view = &second, request.selection = &sel, request.zbuffer = &shown.z;
    request.removal = guard;
    auto t = take(testdata::context(), first, list, request);
    ASSERT_TRUE(t) << t.error().message;
    State more = first;
    apply_cut(more, t->hits, {false, true});
    const auto before = score(*room_, first, id), after = score(*room_, more, id);
    print(guard ? "more guarded" : "more unguarded", after);
    double most = 0, left_before = 0, left_after = 0;
    for (std::size_t c = 0; c < after.size(); ++c) {
      most = std::max(most, after[c].wrong_fraction());
      left_before += double(before[c].left), left_after += double(after[c].left);
    }
    if (guard) {
      EXPECT_GT(t->removed_drawn, 1000u);
      EXPECT_LE(most, 0.001);
      EXPECT_LT(left_after, 0.8 * left_before);  // the rest of the teapot goes
    } else {
      EXPECT_GT(most, 0.003);  // the pitfall the guard removes
    }
  }
}

// --ref-mask: a reference's own pixels, the teapot's in ref2. Alone it takes exactly the
// mask's pixels that are on; with whole it takes the teapot from every reference (measured:
// 0.68-0.95% of it left in the other references, against 100% without whole).
TEST_F(CutWhole, ReferenceMasksSelectTheirOwnPixels) {
  const State start = initial_state(room_->scene);
  const float id = object_id(*room_, "teapot");
  const DrawList list = *load_draw_list(testdata::pool(), room_->scene, start);
  RefMask mask{2, Mask(room_->ids[2].pixels.size())};
  for (std::size_t p = 0; p < mask.mask.size(); ++p) mask.mask[p] = room_->ids[2].pixels[p] == id;
  for (bool whole : {false, true}) {
    TakeRequest request;
    request.ref_masks = {mask};
    request.whole = whole;
    auto t = take(testdata::context(), start, list, request);
    ASSERT_TRUE(t) << t.error().message;
    State cut = start;
    apply_cut(cut, t->hits, {});
    const auto s = score(*room_, cut, id);
    print(whole ? "ref2 whole" : "ref2 mask", s);
    for (std::size_t c = 0; c < s.size(); ++c) {
      EXPECT_LE(s[c].wrong_fraction(), 0.003) << c;
      if (!whole && c != 2) {
        EXPECT_EQ(s[c].left, s[c].object) << c;
      } else {
        EXPECT_LE(s[c].left_fraction(), 0.01) << c;  // measured <= 0.95%
      }
    }
    EXPECT_EQ(s[2].left, 0u);
    EXPECT_EQ(s[2].wrong, 0u);
  }
}

// The grow is a fixed point of monotone steps: the same masks on 1 thread as on 4.
TEST_F(CutWhole, SameHitsAtAnyThreadCount) {
  const State start = initial_state(room_->scene);
  const float id = object_id(*room_, "vase");
  const DisplayView& view = start.views[0];
  const DrawList list = *load_draw_list(testdata::pool(), room_->scene, start);
  const RenderResult shown = *render_view(testdata::context(), start, list, view.camera);
  const Selection sel = truth_selection(*room_, view.camera, id, *gl_);
  const Hits hits = *classify_against(testdata::pool(), start, list, view, sel, kDefaultTolerance,
                                      shown.z, false);
  const GuardView guard{view.camera, shown.z, sel};
  std::vector<Hits> out;
  for (int threads : {1, 4}) {
    ThreadPool pool(threads);
    Hits h = hits;
    ASSERT_TRUE(grow_whole(pool, start, list, std::span(&guard, 1), {}, hits.masks, {}, {}, h));
    out.push_back(std::move(h));
  }
  EXPECT_GT(out[0].count, hits.count + 500);
  EXPECT_EQ(out[0].count, out[1].count);
  EXPECT_EQ(out[0].masks, out[1].masks);
}

}  // namespace
}  // namespace ibr
