// Editing II (import, thesis §5.10-5.11) on ibr-synth scenes: placement by the display view,
// edited scenes keeping their edits, imports of imports, shared components, economy, and the
// docs/design.md §8 hard cases (a scene 1e5 units away, a scene in mm).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/import.hpp"
#include "edit/layers.hpp"
#include "pipeline/scene_render.hpp"
#include "raster/selection.hpp"
#include "state/check.hpp"
#include "support/scratch.hpp"
#include "support/test_context.hpp"
#include "synth/scenes.hpp"
#include "synth/write.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

// PSNR of linear RGB in [0, 1] over every pixel (holes are black in both).
double psnr(const Image& a, const Image& b) {
  double se = 0;
  for (std::size_t p = 0; p < a.pixels.size(); ++p) {
    if (p % 4 == 3) continue;
    const double d = double(a.pixels[p]) - b.pixels[p];
    se += d * d;
  }
  const double mse = se / (a.pixels.size() / 4 * 3);
  return 10 * std::log10(1.0 / std::max(mse, 1e-20));
}

RenderResult draw(const Workspace& w, const Camera& cam, bool z = false) {
  RenderSettings s;
  s.aovs.z = z;
  auto r = render_scene(testdata::context(), w.scenes, w.state, cam, s, {});
  EXPECT_TRUE(r) << r.error().message;
  return r ? std::move(r->result) : RenderResult{};
}

Workspace open(const fs::path& scene, const std::string& state = "") {
  auto w = open_workspace(scene, state);
  EXPECT_TRUE(w) << w.error().message;
  return w ? std::move(*w) : Workspace{};
}

// A copy of `scene`'s manifest beside it, its world moved by `offset` after scaling it by
// `scale` (depth_scale too), in `units`; the same images.
fs::path transformed_copy(const Scene& scene, const std::string& file, double scale,
                          const glm::dvec3& offset, const std::string& units) {
  Json comps = Json::array();
  for (const ComponentInfo& c : scene.components) {
    comps.push_back({{"name", c.name},
                     {"color", c.color_path.filename().string()},
                     {"depth", c.depth_path.filename().string()},
                     {"depth_kind", c.depth_kind == DepthKind::kZ ? "z" : "range"},
                     {"depth_scale", c.depth_scale * scale},
                     {"depth_channel", c.depth_channel.empty() ? "Z" : c.depth_channel},
                     {"camera",
                      {{"eyep",
                        {scale * c.camera.eyep.x + offset.x, scale * c.camera.eyep.y + offset.y,
                         scale * c.camera.eyep.z + offset.z}},
                       {"P", camera_to_json(c.camera)["P"]}}}});
  }
  const fs::path out = scene.manifest_path.parent_path() / file;
  EXPECT_TRUE(write_manifest(
      out, Json{{"ibr_scene", 1}, {"name", scene.name}, {"units", units}, {"components", comps}}));
  return out;
}

class ImportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testdata::scratch("import"));
    ASSERT_TRUE(synth::write_scene("dining", *dir_ / "dining", 3, 320, 240));
    ASSERT_TRUE(synth::write_scene("teapot", *dir_ / "teapot", 2, 320, 240));
    ASSERT_TRUE(synth::write_scene("statue", *dir_ / "statue", 1, 320, 240));
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path dining() { return *dir_ / "dining/scene.json"; }
  static fs::path teapot() { return *dir_ / "teapot/scene.json"; }
  static fs::path statue() { return *dir_ / "statue/scene.json"; }
  // Dining's reference-0 pose with the teapot views' intrinsics (fov 50, 320x240): the two
  // cameras of the placement then share intrinsics, as the thesis' windows did.
  static Camera display() {
    LookAt la = synth::reference_look_ats("dining", 1)[0];
    la.fov_deg = synth::reference_look_ats("teapot", 1)[0].fov_deg;
    return *camera_from_look_at(la, 320, 240);
  }
  // An edit of the teapot scene: cut a box of its main view, paste it, move it 0.2 right.
  static Workspace edited_teapot() {
    Workspace w = open(teapot());
    Selection sel{320, 240, std::vector<std::uint8_t>(320 * 240, 0)};
    add_box(sel, {170, 60, 300, 200});
    auto hits =
        classify(testdata::context(), w.state, *load_draw_list(testdata::pool(), w.scenes, w.state),
                 w.state.views[0], sel, kDefaultTolerance);
    EXPECT_TRUE(hits && hits->count > 1000);
    apply_cut(w.state, *hits, {});
    EXPECT_TRUE(apply_paste(w.state, "spout"));
    transform_layer(w.state, 1, translation_in_camera(w.state.views[0].camera, {0.2, 0, 0}));
    return w;
  }
  static inline fs::path* dir_ = nullptr;
};

// The statue's and the teapot's views share intrinsics (fov 50, 320x240), as the thesis'
// windows did; their rooms overlap in depth, so the composite takes from both.
TEST_F(ImportTest, PlaceViewShowsTheImportAsItsInitialViewSawIt) {
  const Workspace base = open(statue());
  const Workspace pot = open(teapot());
  Workspace w = base;
  auto r = apply_import(w, pot, w.state.views[0], {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->scenes_added, 1u);
  EXPECT_EQ(r->components_added, 2u);
  EXPECT_EQ(w.state.active_layer, 1u);
  // The depth composite of the base render and the teapot scene seen by its own view 0.
  const RenderResult a = draw(base, base.state.views[0].camera, true);
  const RenderResult b = draw(pot, pot.state.views[0].camera, true);
  RenderResult want = a;
  std::size_t from_import = 0;
  for (std::size_t p = 0; p < a.z.pixels.size(); ++p) {
    const float za = a.z.pixels[p], zb = b.z.pixels[p];
    if (zb > 0 && (za <= 0 || zb < za)) {
      ++from_import;
      for (int c = 0; c < 4; ++c) want.color.pixels[4 * p + c] = b.color.pixels[4 * p + c];
    }
  }
  const RenderResult got = draw(w, w.state.views[0].camera);
  const double db = psnr(got.color, want.color);
  std::printf(
      "place view: %zu of %zu pixels from the import; PSNR vs the depth composite "
      "%.1f dB\n",
      from_import, a.z.pixels.size(), db);
  EXPECT_GT(from_import, a.z.pixels.size() / 10);
  EXPECT_LT(from_import, a.z.pixels.size() * 9 / 10);
  EXPECT_GE(db, 40.0);
}

TEST_F(ImportTest, AnEditedSceneKeepsItsEdits) {
  const Workspace pot = edited_teapot();
  Workspace w = open(dining());
  ImportOptions opt;
  opt.name = "pot";
  auto r = apply_import(w, pot, w.state.views[0], opt);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(w.state.layers.back().sublayers.size(), 2u);  // both imported layers, one layer
  // A second display view of the base, and the camera that sees the same in the teapot's world.
  const Camera second = w.scenes[0].components[1].camera;
  const glm::dmat4 inv = glm::inverse(r->placement);
  const Camera corresponding =
      *camera_from_eyep_P(glm::dvec3(inv * glm::dvec4(second.eyep, 1.0)),
                          glm::dmat3(inv) * second.P, second.width, second.height);
  w.state.render.show_only_active = true;  // the import alone
  const RenderResult got = draw(w, second);
  const RenderResult want = draw(pot, corresponding);
  const double db = psnr(got.color, want.color);
  std::size_t covered = 0;
  for (std::size_t p = 3; p < got.color.pixels.size(); p += 4) covered += got.color.pixels[p] > 0;
  std::printf("edited scene imported, second view: %zu pixels covered, PSNR %.1f dB\n", covered,
              db);
  EXPECT_GT(covered, got.color.pixels.size() / 4 / 4);
  EXPECT_GE(db, 40.0);
}

TEST_F(ImportTest, ImportsOfImportsComposeAndRoundTrip) {
  const glm::dmat4 m1 = translation_in_camera(display(), {0.3, -0.1, 0.5}) *
                        rotation_in_camera(display(), 'y', 20, {0, 1, 0});
  const glm::dmat4 m2 =
      scaling_about(1.5, {1, 2, 3}) * rotation_in_camera(display(), 'x', -35, {0.5, 0, 0});
  // Level 1: the edited teapot into dining; level 2: that state into a second dining (the
  // same manifest under another name, so it counts as another scene).
  const Workspace pot = edited_teapot();
  Workspace one = open(dining());
  ImportOptions o1;
  o1.place = Placement::kTransform;
  o1.transform = m1;
  ASSERT_TRUE(apply_import(one, pot, one.state.views[0], o1));
  const fs::path level1 = *dir_ / "level1/state.json";
  fs::create_directories(level1.parent_path());
  ASSERT_TRUE(write_state(level1, one.state));
  const fs::path dining2 = transformed_copy(open(dining()).scenes[0], "scene2.json", 1.0, {}, "m");
  Workspace two = open(dining2);
  ImportOptions o2;
  o2.place = Placement::kTransform;
  o2.transform = m2;
  ASSERT_TRUE(apply_import(two, open(dining(), level1.string()), two.state.views[0], o2));
  // Level 3: that into the teapot scene itself, by the display view.
  const fs::path level2 = *dir_ / "level2/deeper/state.json";
  fs::create_directories(level2.parent_path());
  ASSERT_TRUE(write_state(level2, two.state));
  Workspace three = open(teapot());
  auto r3 = apply_import(three, open(dining2, level2.string()), three.state.views[0], {});
  ASSERT_TRUE(r3) << r3.error().message;
  // The moved teapot sublayer, three levels down: placement3 · m2 · m1 · move.
  const glm::dmat4 move = pot.state.layers[1].sublayers[0].world_from_object;
  const glm::dmat4 want = r3->placement * m2 * m1 * move;
  const Layer& top = three.state.layers.back();
  double err = 0;
  bool found = false;
  for (const Sublayer& sub : top.sublayers) {
    double e = 0;
    for (int c = 0; c < 4; ++c) {
      for (int k = 0; k < 4; ++k)
        e = std::max(e, std::abs(sub.world_from_object[c][k] - want[c][k]));
    }
    if (e < 1e-6) found = true, err = e;
  }
  EXPECT_TRUE(found);
  EXPECT_LE(err, 1e-9);
  // The teapot scene appears once: as the base here, shared by the import.
  EXPECT_EQ(three.state.scenes.size(), 3u);  // teapot, dining2, dining
  // Save, reload, save: identical bytes; scene paths relative to the state's folder.
  const fs::path out = *dir_ / "level3/state.json";
  fs::create_directories(out.parent_path());
  ASSERT_TRUE(write_state(out, three.state));
  const std::string bytes = *read_text_file(out, 1 << 26);
  EXPECT_NE(bytes.find("\"../dining/scene.json\""), std::string::npos);
  Workspace again = open(teapot(), out.string());
  const fs::path out2 = *dir_ / "level3/again.json";
  ASSERT_TRUE(write_state(out2, again.state));
  EXPECT_EQ(*read_text_file(out2, 1 << 26), bytes);
}

TEST_F(ImportTest, OneSceneImportedTwiceIsReadOnce) {
  Workspace w = open(dining());
  const Workspace pot = open(teapot());
  ASSERT_TRUE(apply_import(w, pot, w.state.views[0], {}));
  auto r = apply_import(w, pot, w.state.views[0], {});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->components_added, 0u);
  EXPECT_EQ(w.state.components.size(), 5u);
  EXPECT_EQ(w.state.layers[2].name, "teapot-2");
  auto s = render_scene(testdata::context(), w.scenes, w.state, w.state.views[0].camera, {}, {},
                        *parse_references("all"));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->stats.components_loaded, 5u);  // 3 + 2, not 3 + 4
  // Moving the second instance leaves the first in place.
  Workspace first = w;
  first.state.active_layer = 1;
  first.state.render.show_only_active = true;
  const RenderResult before = draw(first, w.state.views[0].camera);
  transform_layer(w.state, 2, translation_in_camera(w.state.views[0].camera, {0.5, 0, 0}));
  EXPECT_EQ(w.state.layers[1].sublayers[0].world_from_object,
            first.state.layers[1].sublayers[0].world_from_object);
  first.state.layers = w.state.layers;
  const RenderResult after = draw(first, w.state.views[0].camera);
  EXPECT_EQ(before.color.pixels, after.color.pixels);
  const RenderResult both = draw(w, w.state.views[0].camera);
  const RenderResult unmoved = draw(open(dining()), w.state.views[0].camera);
  EXPECT_NE(both.color.pixels, unmoved.color.pixels);
}

TEST_F(ImportTest, ComponentsOffInEveryVisibleLayerAreNotRead) {
  Workspace w = open(dining());
  ASSERT_TRUE(apply_import(w, open(teapot()), w.state.views[0], {}));
  // Only the base layer visible: the teapot's components are not loaded.
  w.state.active_layer = 0;
  w.state.render.show_only_active = true;
  auto s = render_scene(testdata::context(), w.scenes, w.state, w.state.views[0].camera, {}, {});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->stats.components_loaded, 3u);
  // The import deleted: its components are off everywhere, and their files are never opened.
  ASSERT_TRUE(delete_layer(w.state, 1));
  w.state.render.show_only_active = false;
  const fs::path out = *dir_ / "deleted.json";
  ASSERT_TRUE(write_state(out, w.state));
  Workspace again = open(dining(), out.string());
  ASSERT_EQ(again.scenes.size(), 2u);
  for (const ComponentInfo& c : again.scenes[1].components) EXPECT_TRUE(c.skipped);
}

// Cut, copy, paste, move, combine, delete, skins, modes, AOVs and the mask sheet work on
// imported components as on the base scene's.
TEST_F(ImportTest, EveryEditWorksOnImportedComponents) {
  Workspace w = open(dining());
  ASSERT_TRUE(apply_import(w, open(teapot()), w.state.views[0], {}));
  const DisplayView view = w.state.views[0];
  Selection sel{320, 240, std::vector<std::uint8_t>(320 * 240, 0)};
  add_box(sel, {0, 0, 320, 240});
  auto hits =
      classify(testdata::context(), w.state, *load_draw_list(testdata::pool(), w.scenes, w.state),
               view, sel, kDefaultTolerance);
  ASSERT_TRUE(hits);
  // The active layer is the import: only teapot components are hit.
  std::uint64_t base_hits = 0, import_hits = 0;
  for (std::size_t c = 0; c < hits->masks[0].size(); ++c) {
    for (std::uint8_t v : hits->masks[0][c]) (c < 3 ? base_hits : import_hits) += v != 0;
  }
  EXPECT_EQ(base_hits, 0u);
  EXPECT_GT(import_hits, 1000u);  // the teapot scene lies mostly behind the dining room
  const RenderResult whole = draw(w, view.camera);
  Workspace cut = w;
  apply_cut(cut.state, *hits, {});
  ASSERT_TRUE(apply_paste(cut.state, "pasted"));
  EXPECT_EQ(draw(cut, view.camera).color.pixels, whole.color.pixels);  // pasted back: no seam
  transform_layer(cut.state, 2, translation_in_camera(view.camera, {0.3, 0, 0}));
  EXPECT_NE(draw(cut, view.camera).color.pixels, whole.color.pixels);
  ASSERT_TRUE(combine_layers(cut.state, {1, 2}));
  ASSERT_TRUE(delete_layer(cut.state, 1));
  EXPECT_EQ(draw(cut, view.camera).color.pixels, draw(open(dining()), view.camera).color.pixels);
  // Modes, skins and AOVs: the component AOV names the state's imported components.
  for (RenderMode mode : {RenderMode::kPoint, RenderMode::kLine, RenderMode::kTriangle}) {
    RenderSettings s;
    s.mode = mode;
    s.aovs.component = true;
    auto r = render_scene(testdata::context(), w.scenes, w.state, view.camera, s, {});
    ASSERT_TRUE(r);
    std::set<std::uint32_t> ids;
    for (std::size_t p = 0; p < r->result.ids.size(); p += 4) ids.insert(r->result.ids[p]);
    EXPECT_TRUE(ids.count(3) || ids.count(4)) << "mode " << int(mode);
    if (mode == RenderMode::kTriangle) {
      EXPECT_GT(r->stats.render.triangles_skin, 0u);
    }
  }
  auto sheet = mask_sheet(w.scenes, w.state, 32);
  ASSERT_TRUE(sheet);
  EXPECT_EQ(sheet->width, 5 * 36 + 4);
}

// docs/design.md §8: the same teapot 1e5 units away, or in mm, renders the same once placed.
TEST_F(ImportTest, FarAndMillimetreScenesRenderTheSame) {
  const Workspace pot = open(teapot());
  const fs::path far = transformed_copy(pot.scenes[0], "far.json", 1.0, {1e5, -2e5, 1e5}, "m");
  const fs::path mm = transformed_copy(pot.scenes[0], "mm.json", 1000.0, {}, "mm");
  auto placed = [&](const fs::path& scene, const ImportOptions& opt) {
    Workspace w = open(dining());
    auto r = apply_import(w, open(scene), w.state.views[0], opt);
    EXPECT_TRUE(r) << r.error().message;
    return draw(w, w.state.views[0].camera);
  };
  const RenderResult near_view = placed(teapot(), {});
  const double far_view = psnr(placed(far, {}).color, near_view.color);
  const double mm_view = psnr(placed(mm, {}).color, near_view.color);
  ImportOptions world;
  world.place = Placement::kWorld;
  const RenderResult near_world = placed(teapot(), world);
  ImportOptions back;
  back.place = Placement::kTransform;
  back.transform = glm::dmat4(1.0);
  back.transform[3] = glm::dvec4(-1e5, 2e5, -1e5, 1);
  const double far_world = psnr(placed(far, back).color, near_world.color);
  back.transform = glm::dmat4(0.001);
  back.transform[3][3] = 1;
  const double mm_world = psnr(placed(mm, back).color, near_world.color);
  std::printf(
      "PSNR vs the nearby scene in m: 1e5 away %.1f / %.1f dB, in mm %.1f / %.1f dB "
      "(--place view / --transform)\n",
      far_view, far_world, mm_view, mm_world);
  for (double db : {far_view, far_world, mm_view, mm_world}) EXPECT_GE(db, 40.0);
}

TEST_F(ImportTest, RefusesWhatCannotBePlaced) {
  Workspace w = open(dining());
  ImportOptions opt;
  opt.place = Placement::kTransform;
  opt.transform = glm::dmat4(1.0);
  opt.transform[2] = glm::dvec4(0.0);  // flattens z
  auto r = apply_import(w, open(teapot()), w.state.views[0], opt);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "the transform is singular");
  EXPECT_EQ(w.state.layers.size(), 1u);
  glm::dmat4 tiny(1e-5);  // micrometres into metres: small, not singular
  tiny[3][3] = 1;
  EXPECT_TRUE(check_world_from_object(tiny));
  {  // and a state holding it reads back (the state's check is the same, relative one)
    Workspace small = open(dining());
    ImportOptions o;
    o.place = Placement::kTransform;
    o.transform = tiny;
    ASSERT_TRUE(apply_import(small, open(teapot()), small.state.views[0], o));
    const fs::path out = *dir_ / "tiny.json";
    ASSERT_TRUE(write_state(out, small.state));
    EXPECT_TRUE(open_workspace(dining(), out.string()));
  }
  glm::dmat4 nan(1.0);
  nan[3][0] = std::nan("");
  EXPECT_FALSE(check_world_from_object(nan));
  opt.name = "layer0";
  opt.transform = glm::dmat4(1.0);
  EXPECT_FALSE(apply_import(w, open(teapot()), w.state.views[0], opt));
}

// Units: known names scale, equal names (known or not) do not, and differing names that cannot
// be converted are refused by --place view and world (never a silent scale of 1).
TEST_F(ImportTest, UnitsScaleOrAreRefused) {
  const Workspace pot = open(teapot());
  Scene m = pot.scenes[0], mm = m, yd = m, yd2 = m;
  mm.units = "mm";
  yd.units = yd2.units = "yd";
  yd.manifest_path = "yd/scene.json";
  EXPECT_DOUBLE_EQ(*unit_scale(m, mm), 0.001);
  EXPECT_DOUBLE_EQ(*unit_scale(mm, m), 1000.0);
  EXPECT_EQ(*unit_scale(yd, yd2), 1.0);
  for (auto r : {unit_scale(m, yd), unit_scale(yd, m)}) {
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("yd/scene.json: units \"yd\" cannot be converted to \"m\""),
              std::string::npos)
        << r.error().message;
  }
  const fs::path yards = transformed_copy(pot.scenes[0], "yards.json", 1.0, {}, "yd");
  for (Placement place : {Placement::kView, Placement::kWorld}) {
    Workspace w = open(dining());
    ImportOptions opt;
    opt.place = place;
    auto r = apply_import(w, open(yards), w.state.views[0], opt);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("--transform"), std::string::npos) << r.error().message;
    EXPECT_EQ(w.state.layers.size(), 1u);
  }
  Workspace w = open(dining());
  ImportOptions opt;
  opt.place = Placement::kTransform;  // the user's own scale: accepted
  EXPECT_TRUE(apply_import(w, open(yards), w.state.views[0], opt));
}

}  // namespace
}  // namespace ibr
