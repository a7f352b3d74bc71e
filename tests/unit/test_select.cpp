// Reference selection (pipeline/select.hpp) and the conservative reach of classification
// (edit/reach.hpp) on ibr-synth captures: the selection's choices, its determinism, that the
// reach test never drops a box that can land in the window, and that a cut made in one view of
// a 64-view capture, whose display draws a few references, holds from every reference camera.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/reach.hpp"
#include "pipeline/scene_render.hpp"
#include "pipeline/select.hpp"
#include "pipeline/sequence.hpp"
#include "scene/pack.hpp"
#include "support/scratch.hpp"
#include "support/test_context.hpp"
#include "synth/synth.hpp"
#include "synth/write.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;
using Kind = ReferenceChoice::Kind;

TEST(SelectTest, ParsesReferences) {
  EXPECT_EQ(parse_references("auto")->kind, Kind::kAuto);
  EXPECT_EQ(parse_references("all")->kind, Kind::kAll);
  auto n = parse_references("12");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->kind, Kind::kCount);
  EXPECT_EQ(n->count, 12);
  auto names = parse_references("ref3,ref1,ref3");
  ASSERT_TRUE(names);
  EXPECT_EQ(names->kind, Kind::kNames);
  EXPECT_EQ(names->names, (std::vector<std::string>{"ref3", "ref1"}));
  EXPECT_EQ(references_text(*names), "ref3,ref1");
  for (const char* bad : {"", "0", "4097", "a,,b", ",a", "a,"}) {
    EXPECT_FALSE(parse_references(bad)) << bad;
  }
}

// A 16-view hand-held arc of the dining room at 320 x 240.
class SelectSceneTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = testdata::scratch("select/arc16");
    ASSERT_TRUE(synth::write_scene("dining", dir, 16, 320, 240, synth::Layout::kArc));
    scene_ = new Scene(*load_scene(dir / "scene.json"));
  }
  static void TearDownTestSuite() { delete scene_; }
  static std::vector<std::size_t> choose(const Camera& display, const ReferenceChoice& choice,
                                         int threads, SelectStats* stats = nullptr) {
    std::vector<SelectCandidate> cands(scene_->components.size());
    for (std::size_t k = 0; k < cands.size(); ++k) {
      cands[k].camera = &scene_->components[k].camera;
      cands[k].placements.push_back({});
    }
    auto fetch = [&](std::size_t k) { return load_proxy(scene_->components[k]); };
    ThreadPool pool(threads);
    return *select_references(display, cands, choice, fetch, stats, pool);
  }
  static inline Scene* scene_ = nullptr;
};

TEST_F(SelectSceneTest, ADisplayAtAReferenceChoosesItAndFewOthers) {
  for (std::size_t k : {0u, 7u, 15u}) {
    SelectStats st;
    const std::vector<std::size_t> chosen = choose(scene_->components[k].camera, {}, 1, &st);
    EXPECT_NE(std::find(chosen.begin(), chosen.end(), k), chosen.end()) << k;
    EXPECT_LE(chosen.size(), 8u) << k;        // of 16 views 13 degrees apart
    EXPECT_LT(st.proxies_fetched, 16u) << k;  // the patience ends the fetching early
    EXPECT_GE(st.cells_covered + 2, st.cells_seen) << k;
  }
}

TEST_F(SelectSceneTest, TheChoiceIsTheSameWhateverTheThreads) {
  const Camera& display = scene_->components[4].camera;
  for (const ReferenceChoice& c : {*parse_references("auto"), *parse_references("3")}) {
    const auto one = choose(display, c, 1), four = choose(display, c, 4);
    EXPECT_EQ(one, four) << references_text(c);
  }
  EXPECT_EQ(choose(display, *parse_references("3"), 2).size(), 3u);
}

TEST_F(SelectSceneTest, TheDrawListLoadsOnlyTheChosen) {
  const State state = initial_state(*scene_);
  const DrawSelection names{scene_->components[2].camera, *parse_references("ref9,ref2")};
  auto list = load_draw_list(testdata::pool(), *scene_, state, {}, &names);
  ASSERT_TRUE(list);
  ASSERT_EQ(list->items.size(), 2u);
  EXPECT_EQ(list->items[0].component, 2u);  // state order, not the order named
  EXPECT_EQ(list->items[1].component, 9u);
  EXPECT_EQ(list->drawn, std::vector<std::uint8_t>(16, 1));
  const DrawSelection unknown{scene_->components[2].camera, *parse_references("nope")};
  auto bad = load_draw_list(testdata::pool(), *scene_, state, {}, &unknown);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("no component named \"nope\""), std::string::npos);
  const DrawSelection off{scene_->components[2].camera, *parse_references("ref3")};
  auto disabled = load_draw_list(testdata::pool(), *scene_, state, {"ref3"}, &off);
  ASSERT_FALSE(disabled);
  EXPECT_NE(disabled.error().message.find("\"ref3\" is not drawn"), std::string::npos);
}

// Many displays (a camera path): each display's choice is the one it gets alone, and only
// the components some display chose are loaded (all of them with load_all).
TEST_F(SelectSceneTest, ManyDisplaysLoadTheUnionOfTheirChoices) {
  const State state = initial_state(*scene_);
  const std::vector<Camera> displays = {scene_->components[1].camera, scene_->components[3].camera};
  DrawSelection many;
  many.displays = displays;
  auto list = load_draw_list(testdata::pool(), *scene_, state, {}, &many);
  ASSERT_TRUE(list);
  ASSERT_EQ(list->chosen.size(), 2u);
  std::vector<std::uint8_t> loaded(16, 0);
  for (const DrawItem& it : list->items) loaded[it.component] = 1;
  std::vector<std::uint8_t> either(16, 0);
  for (std::size_t d = 0; d < displays.size(); ++d) {
    const DrawSelection alone{displays[d], {}};
    auto one = load_draw_list(testdata::pool(), *scene_, state, {}, &alone);
    ASSERT_TRUE(one);
    ASSERT_EQ(one->chosen.size(), 1u);
    EXPECT_EQ(list->chosen[d], one->chosen[0]) << d;
    for (std::size_t c = 0; c < 16; ++c) either[c] |= one->chosen[0][c];
  }
  EXPECT_EQ(loaded, either);
  EXPECT_LT(list->items.size(), 16u);  // views 1 and 3 of the arc do not need the far end
  many.load_all = true;
  auto all = load_draw_list(testdata::pool(), *scene_, state, {}, &many);
  ASSERT_TRUE(all);
  EXPECT_EQ(all->items.size(), 16u);
  EXPECT_EQ(all->chosen, list->chosen);
}

// A sequence reads the references its frames chose, not the capture; over a budget (here two
// references' worth) it draws its frames in blocks, each loading the references its frames
// chose: the same frames, byte for byte, for references read again per block.
TEST_F(SelectSceneTest, ASequenceOverBudgetDrawsTheSameFramesInBlocks) {
  const State state = initial_state(*scene_);
  std::vector<Camera> displays;
  for (std::size_t k : {0u, 1u, 2u, 3u}) displays.push_back(scene_->components[k].camera);
  auto run = [&](std::uint64_t budget, SequenceStats& st) {
    SequenceOptions o;
    o.settings.mode = RenderMode::kPoint;
    o.budget_bytes = budget;
    std::vector<Image> frames(displays.size());
    auto sink = [&](std::size_t k, RenderResult& r) -> Status {
      frames[k] = r.color;
      return {};
    };
    EXPECT_TRUE(render_sequence(testdata::context(), std::span<const Scene>(scene_, 1), state,
                                displays, o, sink, st));
    return frames;
  };
  SequenceStats one, blocks;
  const std::vector<Image> a = run(kSequenceBudgetBytes, one);
  const std::vector<Image> b = run(2ull * 320 * 240 * 21, blocks);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].pixels, b[k].pixels) << k;
  EXPECT_EQ(one.frames, displays.size());
  EXPECT_EQ(blocks.frames, displays.size());
  EXPECT_LT(one.components_loaded, 16u);                       // the frames' union, not the capture
  EXPECT_GT(blocks.components_loaded, one.components_loaded);  // loaded again per block
}

// Every point of a box that lands in a selected cell within its depth window must make
// box_may_reach say so (random boxes seen between two cameras of the arc).
TEST_F(SelectSceneTest, ReachNeverDropsABoxThatLands) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Camera& display = scene_->components[3].camera;
  int reached = 0, landed = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Camera& ref = scene_->components[rng() % 16].camera;
    const glm::dmat4 A = warp_matrix(ref, glm::dmat4(1.0), display);
    const double x0 = u(rng) * ref.width, y0 = u(rng) * ref.height;
    const double x1 = x0 + 1 + 31 * u(rng), y1 = y0 + 1 + 31 * u(rng);
    const double d0 = 0.1 + 2 * u(rng), d1 = d0 * (1 + u(rng));
    // A window of 16 x 16 pixels around where the box's centre lands (or anywhere), its depth
    // that of the centre give or take a random amount.
    const glm::dvec4 m = A * glm::dvec4((x0 + x1) / 2, (y0 + y1) / 2, 1.0, (d0 + d1) / 2);
    const bool centre_in = m.z > 0 && m.w > 0;
    int cx = int(u(rng) * display.width), cy = int(u(rng) * display.height);
    float z = float(0.5 + 4 * u(rng));
    if (centre_in && u(rng) < 0.7) {
      cx = int(m.x / m.z + 20 * (u(rng) - 0.5)), cy = int(m.y / m.z + 20 * (u(rng) - 0.5));
      z = float(m.z / m.w * (0.8 + 0.4 * u(rng)));
    }
    Image zb(display.width, display.height, 1);
    std::vector<float> allow(std::size_t(display.width) * display.height, -1.f);
    const float a = float(0.01 + 0.2 * u(rng)) * z;
    for (int j = std::max(0, cy - 8); j < std::min(display.height, cy + 8); ++j) {
      for (int i = std::max(0, cx - 8); i < std::min(display.width, cx + 8); ++i) {
        zb.at(i, j) = z;
        allow[std::size_t(j) * display.width + i] = a;
      }
    }
    const SelectionWindow w = selection_window(zb, allow);
    bool lands = false;
    for (int s = 0; s < 200 && !lands; ++s) {
      const glm::dvec4 q = A * glm::dvec4(x0 + (x1 - x0) * u(rng), y0 + (y1 - y0) * u(rng), 1.0,
                                          d0 + (d1 - d0) * u(rng));
      if (!(q.z > 0) || !(q.w > 0)) continue;
      const double x = q.x / q.z, y = q.y / q.z, zz = q.z / q.w;
      if (!(x >= 0 && x < display.width && y >= 0 && y < display.height)) continue;
      const std::size_t p = std::size_t(int(y)) * display.width + std::size_t(int(x));
      lands = allow[p] >= 0 && std::abs(zz - zb.pixels[p]) <= allow[p];
    }
    const bool may = box_may_reach(A, x0, x1, y0, y1, d0, d1, w);
    landed += lands;
    reached += may;
    if (lands) {
      EXPECT_TRUE(may) << "trial " << trial;
    }
  }
  EXPECT_GT(landed, 100);          // the trials do exercise boxes that land
  EXPECT_LT(reached, 1000 - 100);  // and the test does drop boxes
}

// A plate cut from view 0 of a 64-view capture: its display draws a few references, yet every
// reference that sees the plate loses it (it is gone from the render from every reference
// camera), and a packed copy of the capture gives the same hits.
TEST(SelectCaptureTest, ACutHoldsFromEveryReferenceCamera) {
  const fs::path dir = testdata::scratch("select/dining64");
  ASSERT_TRUE(synth::write_scene("dining", dir, 64, 160, 120));
  const Scene scene = *load_scene(dir / "scene.json");
  ASSERT_TRUE(pack_scene(scene, *read_json_file(dir / "scene.json"), dir / "packed"));
  const Scene packed = *load_scene(dir / "packed" / "scene.json");
  float plate = 0;
  const synth::Scene dining = *synth::make_scene("dining");
  for (const synth::Object& o : dining.objects) plate = o.name == "plate0" ? o.id : plate;
  std::vector<Image> ids;
  for (int k = 0; k < 64; ++k)
    ids.push_back(*read_image_raw(dir / ("ref" + std::to_string(k) + "_object.exr")));
  State state = initial_state(scene);
  const DisplayView& view = state.views[0];  // reference 0's camera
  Selection sel{160, 120, std::vector<std::uint8_t>(160 * 120)};
  // The plate's ground-truth mask in view 0, grown by 2 pixels (a user's selection has a margin;
  // without one the plate's rim, drawn by other references just outside it, stays).
  for (int j = 0; j < 120; ++j) {
    for (int i = 0; i < 160; ++i) {
      for (int y = std::max(0, j - 2); y <= std::min(119, j + 2); ++y) {
        for (int x = std::max(0, i - 2); x <= std::min(159, i + 2); ++x) {
          if (ids[0].pixels[std::size_t(y) * 160 + x] == plate) sel.selected[j * 160 + i] = 1;
        }
      }
    }
  }
  auto hits = classify_view(testdata::context(), scene, state, view, sel, kDefaultTolerance);
  ASSERT_TRUE(hits);
  auto packed_hits = classify_view(testdata::context(), packed, initial_state(packed), view, sel,
                                   kDefaultTolerance);
  ASSERT_TRUE(packed_hits);
  EXPECT_EQ(hits->masks, packed_hits->masks);
  const DrawSelection shown{view.camera, {}};
  const std::size_t drawn =
      load_draw_list(testdata::pool(), scene, state, {}, &shown)->items.size();
  std::size_t hit_refs = 0;
  for (const Mask& m : hits->masks[0]) hit_refs += !m.empty();
  EXPECT_LT(drawn, 10u);
  EXPECT_GT(hit_refs, 4 * drawn);  // references the display did not draw were classified
  apply_cut(state, *hits, {});
  RenderSettings rs;
  rs.mode = RenderMode::kPoint;
  rs.aovs.component = rs.aovs.source = true;
  std::size_t all_plate = 0, all_shown = 0;
  for (int k = 0; k < 64; ++k) {
    const Camera& cam = scene.components[k].camera;
    auto r = render_scene(testdata::context(), scene, state, cam, rs, {});
    ASSERT_TRUE(r);
    std::size_t plate_pixels = 0, shown_plate = 0;
    for (float v : ids[k].pixels) plate_pixels += v == plate;
    for (std::size_t p = 0; p < ids[k].pixels.size(); ++p) {
      const std::uint32_t c = r->result.ids[4 * p], s = r->result.ids[4 * p + 1];
      if (c != ~0u) shown_plate += ids[c].pixels[s] == plate;
    }
    // What stays is the plate's rim (as in the view the cut was made in): 4% of its pixels in
    // all, at most 7.5% in one reference, at 160 x 120.
    EXPECT_LE(shown_plate, plate_pixels / 10) << "from ref" << k;
    all_plate += plate_pixels, all_shown += shown_plate;
  }
  EXPECT_LE(all_shown, all_plate / 20);
}

}  // namespace
}  // namespace ibr
