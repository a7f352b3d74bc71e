// Camera paths (camera/camera_path.hpp): a camera goes to a path frame and back unchanged
// (centered, square pixels); the document round-trips and its errors name the field and the
// frame; an orbit keeps every eye at its distance from the pivot, starts at the view and
// steps by equal turns; an interpolation passes through its keyframes and stays smooth.
#include <gtest/gtest.h>

#include <cmath>

#include "camera/camera_path.hpp"
#include "camera/motion.hpp"

namespace ibr {
namespace {

Camera look(glm::dvec3 eye, glm::dvec3 target, double fov = 55) {
  return *camera_from_look_at(LookAt{eye, target, {0, 1, 0}, fov}, 64, 48);
}

void expect_same(const Camera& a, const Camera& b, double tol) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(a.eyep[k], b.eyep[k], tol);
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(a.P[k][r], b.P[k][r], tol);
  }
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
}

TEST(CameraPath, FrameOfACameraGivesItBack) {
  const Camera c = look({1, 2, 3}, {0, 0.5, 0});
  auto f = path_frame_of(c);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_NEAR(f->aspect, 64.0 / 48.0, 1e-12);
  CameraPath p{64, 48, 24, {*f}};
  auto back = path_camera(p, 0);
  ASSERT_TRUE(back);
  expect_same(*back, c, 1e-9);
  // The document round-trips.
  auto again = parse_camera_path(camera_path_json(p), "p.json");
  ASSERT_TRUE(again) << again.error().message;
  ASSERT_EQ(again->frames.size(), 1u);
  expect_same(*path_camera(*again, 0), c, 1e-9);
  EXPECT_EQ(camera_path_json(p)["seconds"].get<double>(), 1.0 / 24);
}

TEST(CameraPath, ErrorsNameTheFieldAndFrame) {
  const Camera c = look({1, 2, 3}, {0, 0.5, 0});
  const Json good = camera_path_json(CameraPath{64, 48, 24, {*path_frame_of(c), *path_frame_of(c)}});
  auto error_of = [](const Json& j) {
    auto r = parse_camera_path(j, "p.json");
    return r ? std::string("ok") : r.error().message;
  };
  EXPECT_EQ(error_of(good), "ok");
  Json j = good;
  j["camera_path"][1]["fov"] = 180;
  EXPECT_NE(error_of(j).find("camera_path[1].fov"), std::string::npos) << error_of(j);
  j = good;
  j["camera_path"][1]["camera_to_world"][0] = 2.0;  // scaled: not rigid
  EXPECT_NE(error_of(j).find("camera_path[1].camera_to_world"), std::string::npos) << error_of(j);
  EXPECT_NE(error_of(j).find("orthonormal"), std::string::npos);
  j = good;
  j["camera_path"][0]["camera_to_world"].erase(15);
  EXPECT_NE(error_of(j).find("camera_path[0].camera_to_world"), std::string::npos) << error_of(j);
  j = good;
  j["camera_path"] = Json::array();
  EXPECT_NE(error_of(j).find("camera_path"), std::string::npos);
  j = good;
  j["camera_type"] = "fisheye";
  EXPECT_NE(error_of(j).find("perspective"), std::string::npos);
  j = good;
  j.erase("render_width");
  EXPECT_NE(error_of(j).find("render_width"), std::string::npos) << error_of(j);
}

TEST(CameraPath, OrbitTurnsEvenlyAboutThePivot) {
  const Camera start = look({0, 1.5, 3}, {0, 0.5, 0});
  const glm::dvec3 pivot(0, 0.5, 0), up(0, 1, 0);
  const std::vector<Camera> orbit = orbit_path(start, pivot, up, 8, {0, 360, false}, 0);
  ASSERT_EQ(orbit.size(), 8u);
  expect_same(orbit[0], start, 1e-12);
  const double r = glm::length(start.eyep - pivot);
  for (std::size_t k = 0; k < orbit.size(); ++k) {
    EXPECT_NEAR(glm::length(orbit[k].eyep - pivot), r, 1e-9) << k;
    EXPECT_NEAR(orbit[k].eyep.y, 1.5, 1e-9) << k;  // about the scene's up: the height stays
    const std::size_t next = (k + 1) % orbit.size();
    const double rh = std::hypot(start.eyep.x - pivot.x, start.eyep.z - pivot.z);  // from the axis
    EXPECT_NEAR(glm::length(orbit[next].eyep - orbit[k].eyep), 2 * rh * std::sin(M_PI / 8), 1e-9);
  }
  // Counterclockwise seen from above (right-handed about +y): +z turns towards +x.
  EXPECT_GT(orbit[2].eyep.x, 2.9);
  // A positive elevation raises the eye, at the same distance, and every frame keeps the
  // raised height; the pivot stays where the start saw it.
  const std::vector<Camera> raised = orbit_path(start, pivot, up, 4, {0, 90, false}, 20);
  EXPECT_GT(raised[0].eyep.y, 1.5 + 0.1);
  EXPECT_NEAR(glm::length(raised[3].eyep - pivot), r, 1e-9);
  EXPECT_NEAR(raised[3].eyep.y, raised[0].eyep.y, 1e-9);
  const auto seen = [&](const Camera& c) {  // the pivot's direction in the camera's axes
    return glm::transpose(camera_axes(c)) * glm::normalize(pivot - c.eyep);
  };
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(seen(raised[2])[a], seen(start)[a], 1e-9);
  // A sweep reaches both ends, centred on the start.
  const std::vector<Camera> sweep = orbit_path(start, pivot, up, 5, {-30, 30, true}, 0);
  expect_same(sweep[2], start, 1e-12);
  EXPECT_NEAR(glm::degrees(std::atan2(sweep[4].eyep.x, sweep[4].eyep.z)), 30, 1e-9);
  EXPECT_NEAR(glm::degrees(std::atan2(sweep[0].eyep.x, sweep[0].eyep.z)), -30, 1e-9);
}

// A z-up capture whose camera looks down steeply: the orbit turns about the scene's up, so no
// frame goes below the start's height (about the camera's own vertical axis, frames dove under
// the floor); the capture's up comes from its cameras' image-up.
TEST(CameraPath, OrbitAboutTheScenesUpNotTheViews) {
  LookAt la{{0, -1, 2}, {0, 0, 0}, {0, 0, 1}, 60};
  const Camera down = *camera_from_look_at(la, 64, 48);
  la.eye = {1, 1, 2.2};
  const Camera other = *camera_from_look_at(la, 64, 48);
  la.eye = {-1.5, 0.5, 1.8};
  const Camera third = *camera_from_look_at(la, 64, 48);
  const Camera cams[] = {down, other, third};
  const glm::dvec3 up = up_of_cameras(cams);
  EXPECT_NEAR(up.z, 1.0, 1e-9);  // upright cameras: their x axes are horizontal
  double lowest = 1e9, lowest_own = 1e9;
  for (const Camera& c : orbit_path(down, {0, 0, 0}, up, 12, {0, 360, false}, 0))
    lowest = std::min(lowest, c.eyep.z);
  for (const Camera& c : orbit_path(down, {0, 0, 0}, -camera_axes(down)[1], 12, {0, 360, false}, 0))
    lowest_own = std::min(lowest_own, c.eyep.z);
  EXPECT_NEAR(lowest, 2.0, 1e-9);  // the start's height
  EXPECT_LT(lowest_own, 0.0);  // the old orbit: under the floor
  const Camera opposite[] = {down, twisted(down, 180)};
  EXPECT_EQ(up_of_cameras(opposite), glm::dvec3(0.0));  // upright and upside down: no mean
}

TEST(CameraPath, InterpolationPassesThroughTheKeys) {
  const Camera a = look({0, 1.5, 3}, {0, 0.5, 0}, 50), b = look({2, 1.5, 2}, {0, 0.5, 0}, 60),
               c = look({3, 1.0, 0}, {0, 0.5, 0}, 40);
  const Camera keys[] = {a, b, c};
  auto path = interpolate_path(keys, 9);
  ASSERT_TRUE(path) << path.error().message;
  ASSERT_EQ(path->size(), 9u);
  expect_same((*path)[0], a, 1e-9);
  expect_same((*path)[4], b, 1e-9);
  expect_same((*path)[8], c, 1e-9);
  // Smooth: no step is far longer than its neighbours.
  for (std::size_t k = 1; k + 1 < path->size(); ++k) {
    const double d0 = glm::length((*path)[k].eyep - (*path)[k - 1].eyep);
    const double d1 = glm::length((*path)[k + 1].eyep - (*path)[k].eyep);
    EXPECT_LT(std::max(d0, d1), 2.5 * std::min(d0, d1)) << k;
  }
  const Camera one[] = {a};
  EXPECT_FALSE(interpolate_path(one, 9));
  EXPECT_FALSE(interpolate_path(keys, 1));
}

}  // namespace
}  // namespace ibr
