// The tools' operations called directly (edit/view_ops.hpp, edit/paint_op.hpp,
// edit/extent.hpp, scene/check_json.hpp): views by name or index and their refusals, the
// paint drawing of ibr-paint, reference cameras, and the extents of the analytic scene, whose
// geometry is known in closed form (support/analytic.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

#include "core/conventions.hpp"
#include "edit/extent.hpp"
#include "edit/paint_op.hpp"
#include "edit/view_ops.hpp"
#include "scene/check_json.hpp"
#include "state/workspace.hpp"
#include "support/analytic.hpp"
#include "support/scratch.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

State three_views() {
  State s;
  Camera c;
  c.width = 16, c.height = 12;
  s.views = {{"main", c}, {"side", c}, {"top", c}};
  s.active_view = "main";
  return s;
}

bool says(const Status& s, const std::string& what) {
  return !s && s.error().message.find(what) != std::string::npos;
}

TEST(ViewOps, ViewsByNameOrIndex) {
  State s = three_views();
  EXPECT_EQ(*find_view_index(s, ""), 0u);  // the active view
  EXPECT_EQ(*find_view_index(s, "2"), 2u);
  EXPECT_EQ(*find_view_index(s, "side"), 1u);
  EXPECT_EQ((*find_view_by(s, "1"))->name, "side");
  EXPECT_NE(find_view_index(s, "3").error().message.find("out of range (views 0..2"),
            std::string::npos);
  EXPECT_NE(find_view_index(s, "back").error().message.find("(views: main, side, top)"),
            std::string::npos);
}

TEST(ViewOps, AddRemoveActivateRefuseEmptyAndDigitNames) {
  State s = three_views();
  Camera c;
  c.width = 8, c.height = 6;
  EXPECT_TRUE(says(add_view(s, "", c), "must not be empty"));
  EXPECT_TRUE(says(add_view(s, "12", c), "all digits"));
  EXPECT_TRUE(says(add_view(s, "side", c), "exists already"));
  EXPECT_EQ(s.views.size(), 3u);
  ASSERT_TRUE(add_view(s, "small", c));
  EXPECT_EQ(s.views.back().camera.width, 8);
  EXPECT_EQ(s.active_view, "main");
  EXPECT_TRUE(says(activate_view(s, ""), "give a display view name or index"));
  EXPECT_TRUE(says(remove_view(s, ""), "give a display view name or index"));
  ASSERT_TRUE(activate_view(s, "3"));
  EXPECT_EQ(s.active_view, "small");
  ASSERT_TRUE(remove_view(s, "small"));  // the active one: the first becomes active
  EXPECT_EQ(s.active_view, "main");
  ASSERT_TRUE(remove_view(s, "0"));
  ASSERT_TRUE(remove_view(s, "side"));
  EXPECT_TRUE(says(remove_view(s, "top"), "only display view"));
  EXPECT_EQ(s.active_view, "top");
  const Json j = views_json(s);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["name"], "top");
  EXPECT_EQ(j[0]["index"], 0);
  EXPECT_EQ(j[0]["active"], true);
  EXPECT_EQ(views_text(s), "top  16x12  eye (0, 0, 0)  (active)\n");
}

TEST(PaintOp, CommandLineOperationsAndTheirErrors) {
  auto box = parse_paint_op(PaintOpKind::kBox, "--box", "1,2,5,6", false);
  ASSERT_TRUE(box);
  EXPECT_EQ(box->xy, (std::vector<double>{1, 2, 5, 6}));
  EXPECT_EQ(box->where, "--box");
  EXPECT_FALSE(parse_paint_op(PaintOpKind::kBox, "--box", "1,2,3", false));
  auto e = parse_paint_op(PaintOpKind::kEllipse, "--ellipse", "4,4,0,2", false);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().message, "--ellipse: radii must be positive");
  EXPECT_FALSE(parse_paint_op(PaintOpKind::kLine, "--line", "1,2", false));  // 2 points needed
  EXPECT_TRUE(parse_paint_op(PaintOpKind::kStroke, "--stroke", "1,2", false));
  EXPECT_FALSE(parse_paint_op(PaintOpKind::kPolygon, "--polygon", "1,2;3,4", false));

  DisplayView view{"main", {}};
  view.camera.width = 16, view.camera.height = 12;
  auto far = parse_paint_op(PaintOpKind::kBox, "--box", "100,100,200,200", false);
  EXPECT_TRUE(says(check_ops_in_view({*far}, view), "--box lies outside the 16x12 display view"));
  PaintOp from_file = *far;
  from_file.where = "ops.json: [0]";
  EXPECT_TRUE(check_ops_in_view({from_file}, view));  // the ops file's are not checked

  // A drawing: a filled box, painted with the current color; the canvas shows it.
  Image display(16, 12, 4);
  PaintDrawing d;
  d.ops = {*box};
  d.color = {0.f, 1.f, 0.f};
  auto canvas = draw_paint(display, view, d);
  ASSERT_TRUE(canvas);
  std::size_t painted = 0;
  for (std::uint8_t v : canvas->painted) painted += v;
  EXPECT_EQ(painted, 16u);  // pixels 1..4 x 2..5
  const Image img = canvas_image(*canvas);
  EXPECT_EQ(img.at(2, 3, 1), 1.f);
  EXPECT_EQ(img.at(10, 10, 1), 0.f);
  d.ops = {*far};
  EXPECT_FALSE(draw_paint(display, view, d));
}

// The analytic scene written to disk and opened as a tool opens it.
class AnalyticScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testdata::scratch("tool_ops/analytic"));
    ASSERT_TRUE(testdata::write_native_scene(*dir_, 2, 64, 48));
  }
  static void TearDownTestSuite() { delete dir_; }
  static inline fs::path* dir_ = nullptr;
};

TEST_F(AnalyticScene, ReferenceCameraByNameOrIndex) {
  auto w = open_workspace(*dir_ / "scene.json", "");
  ASSERT_TRUE(w) << w.error().message;
  const auto& comps = w->scenes[0].components;
  auto by_index = reference_camera(w->scenes, "1");
  auto by_name = reference_camera(w->scenes, comps[1].name);
  ASSERT_TRUE(by_index && by_name);
  EXPECT_EQ(by_index->eyep, comps[1].camera.eyep);
  EXPECT_EQ(by_name->eyep, comps[1].camera.eyep);
  EXPECT_EQ(by_name->width, 64);
  EXPECT_FALSE(reference_camera(w->scenes, "2"));
  EXPECT_FALSE(reference_camera(w->scenes, "nope"));
}

// Every valid pixel's point is on the analytic geometry: the box and centroid of the traced
// hits, to the precision of the stored depth.
TEST_F(AnalyticScene, ExtentsAreThoseOfTheTracedGeometry) {
  auto w = open_workspace(*dir_ / "scene.json", "");
  ASSERT_TRUE(w) << w.error().message;
  auto e = scene_extents(w->scenes, w->state);
  ASSERT_TRUE(e) << e.error().message;
  ASSERT_EQ(e->components.size(), 2u);
  ASSERT_EQ(e->layers.size(), 1u);
  std::uint64_t total = 0;
  for (std::size_t c = 0; c < 2; ++c) {
    const Camera& cam = w->scenes[0].components[c].camera;
    glm::dvec3 lo(1e300), hi(-1e300), sum(0.0);
    std::uint64_t n = 0;
    for (int j = 0; j < cam.height; ++j) {
      for (int i = 0; i < cam.width; ++i) {
        auto hit =
            testdata::trace(cam.eyep, glm::normalize(cam.ray(pixel_center(i), pixel_center(j))));
        if (!hit) continue;
        lo = glm::min(lo, hit->point), hi = glm::max(hi, hit->point), sum += hit->point;
        ++n;
      }
    }
    const Extent& x = e->components[c];
    EXPECT_EQ(x.points, n) << c;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(x.min[k], lo[k], 1e-3) << c << " " << k;
      EXPECT_NEAR(x.max[k], hi[k], 1e-3) << c << " " << k;
      EXPECT_NEAR(x.centroid[k], sum[k] / double(n), 1e-3) << c << " " << k;
    }
    EXPECT_NEAR(x.min.y, 0.0, 1e-3);  // the ground plane y = 0 is the lowest surface
    total += x.points;
  }
  // One layer holds every pixel; moving it moves its extent and the components' alike.
  EXPECT_EQ(e->layers[0].points, total);
  const glm::dvec3 t(1.0, -2.0, 0.5);
  State moved = w->state;
  for (Sublayer& sub : moved.layers[0].sublayers) {
    sub.world_from_object = glm::translate(glm::dmat4(1.0), t) * sub.world_from_object;
  }
  auto m = scene_extents(w->scenes, moved);
  ASSERT_TRUE(m);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(m->layers[0].min[k], e->layers[0].min[k] + t[k], 1e-9);
    EXPECT_NEAR(m->layers[0].centroid[k], e->layers[0].centroid[k] + t[k], 1e-9);
    EXPECT_NEAR(m->components[0].max[k], e->components[0].max[k] + t[k], 1e-9);
  }
  const Json j = extents_json(*m, moved);
  EXPECT_EQ(j["layers"][0]["points"], total);
  EXPECT_EQ(j["components"].size(), 2u);
}

TEST(CheckJson, OneObjectPerComponent) {
  ComponentCheck c;
  c.name = "ref0", c.width = 4, c.height = 3, c.valid_fraction = 0.5, c.depth_min = 1,
  c.depth_max = 2;
  const Json j = check_lines_json({c}, "m");
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["name"], "ref0");
  EXPECT_EQ(j[0]["depth_kind"], "z");
  EXPECT_EQ(j[0]["valid_fraction"], 0.5);
  EXPECT_EQ(j[0]["units"], "m");
}

}  // namespace
}  // namespace ibr
