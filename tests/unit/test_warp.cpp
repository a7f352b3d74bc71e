// The warp of thesis §4.5 against closed-form geometry, and the docs/design.md §8 hard cases.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/analytic.hpp"
#include "warp/warp.hpp"

namespace ibr {
namespace {

using testdata::Rendered;

Camera make(const LookAt& la, int w = 96, int h = 72) {
  auto c = camera_from_look_at(la, w, h);
  EXPECT_TRUE(c);
  return *c;
}

// The four camera forms of docs/design.md §5.1 for one look-at view, parsed from JSON.
Camera as_form(const Camera& c, int form) {
  Json j;
  if (form == 0) return c;
  if (form == 3) {
    j = {{"eyep", {c.eyep.x, c.eyep.y, c.eyep.z}}, {"P", rows_of(c.P * 0.37)}};
  } else {
    Pinhole ph = testdata::look_at_pinhole(c, form == 1 ? CameraAxes::kOpenCV : CameraAxes::kOpenGL);
    j = {{"pinhole",
          {{"fx", ph.fx},
           {"fy", ph.fy},
           {"cx", ph.cx},
           {"cy", ph.cy},
           {"world_from_camera", rows_of(ph.world_from_camera)},
           {"axes", form == 1 ? "opencv" : "opengl"}}}};
  }
  auto r = camera_from_json(j, c.width, c.height, "form");
  EXPECT_TRUE(r);
  return *r;
}

TEST(Warp, SelfWarpLandsOnPixelCenters) {
  for (DepthKind kind : {DepthKind::kZ, DepthKind::kRange}) {
    Camera cam = make(testdata::view(1, {3, -2, 7}, 1.5));
    Rendered r = testdata::render(cam, kind, {3, -2, 7}, 1.5);
    Image disp = disparity_map(cam, r.depth, kind, 1.0);
    glm::dmat4 A = warp_matrix(cam, glm::dmat4(1.0), cam);
    double worst = 0;
    std::size_t n = 0;
    for_each_warped_pixel(A, disp, 0, disp.height, [&](int i, int j, double x, double y, double d) {
      worst = std::max({worst, std::abs(x - pixel_center(i)), std::abs(y - pixel_center(j))});
      EXPECT_NEAR(
          1.0 / d,
          r.depth.at(i, j) * (kind == DepthKind::kZ
                                  ? 1.0
                                  : 1.0 / glm::length(cam.ray(pixel_center(i), pixel_center(j)))),
          1e-4);
      ++n;
    });
    std::size_t valid = 0;
    for (float v : disp.pixels) valid += v > 0;
    EXPECT_EQ(n, valid);
    EXPECT_GT(valid, disp.pixels.size() / 2);
    EXPECT_LT(worst, 1e-6);
  }
}

// Warping reference pixels between cameras of every pair of forms lands within 1e-4 px of
// the analytic projection of the traced surface point (plane, wall, spheres).
TEST(Warp, MatchesAnalyticProjectionAcrossCameraForms) {
  for (int fa = 0; fa < 4; ++fa) {
    for (int fb = 0; fb < 4; ++fb) {
      DepthKind kind = (fa % 2) ? DepthKind::kRange : DepthKind::kZ;
      Camera src = as_form(make(testdata::view(0)), fa);
      Camera dst = as_form(make(testdata::view(3), 120, 90), fb);
      Rendered r = testdata::render(src, kind);
      Image disp = disparity_map(src, r.depth, kind, 1.0);
      glm::dmat4 A = warp_matrix(src, glm::dmat4(1.0), dst);
      double worst = 0;
      int checked = 0;
      for_each_warped_pixel(A, disp, 0, disp.height, [&](int i, int j, double x, double y, double) {
        auto hit = testdata::trace(src.eyep, src.ray(pixel_center(i), pixel_center(j)));
        ASSERT_TRUE(hit);
        Projected p = project(dst, hit->point);
        ASSERT_TRUE(p.in_front);
        worst = std::max({worst, std::abs(p.x - x), std::abs(p.y - y)});
        ++checked;
      });
      EXPECT_GT(checked, 3000);
      EXPECT_LT(worst, 1e-4) << "forms " << fa << " -> " << fb;
    }
  }
}

// docs/design.md §8: the scene moved 1e5 units away and expressed in mm gives the same pixel
// positions (1e-4 px).
TEST(Warp, OffsetAndUnitScaleGiveSamePixelPositions) {
  struct Frame {
    glm::dvec3 offset;
    double scale;
  };
  auto positions = [](Frame f) {
    Camera src = make(testdata::view(0, f.offset, f.scale), 128, 96);
    Camera dst = make(testdata::view(2, f.offset, f.scale), 128, 96);
    Rendered r = testdata::render(src, DepthKind::kZ, f.offset, f.scale);
    Image disp = disparity_map(src, r.depth, DepthKind::kZ, 1.0);
    std::vector<glm::dvec2> out(disp.pixels.size(), glm::dvec2(-1));
    for_each_warped_pixel(warp_matrix(src, glm::dmat4(1.0), dst), disp, 0, disp.height,
                          [&](int i, int j, double x, double y, double) {
                            out[std::size_t(j) * disp.width + i] = {x, y};
                          });
    return out;
  };
  auto base = positions({{0, 0, 0}, 1.0});
  for (Frame f :
       {Frame{{1e5, 1e5, -1e5}, 1.0}, Frame{{0, 0, 0}, 1000.0}, Frame{{1e5, -1e5, 1e5}, 1000.0}}) {
    auto other = positions(f);
    double worst = 0;
    int both = 0;
    for (std::size_t k = 0; k < base.size(); ++k) {
      if (base[k].x < 0 || other[k].x < 0) continue;
      ++both;
      worst = std::max(worst, glm::length(base[k] - other[k]));
    }
    EXPECT_GT(both, 5000);
    EXPECT_LT(worst, 1e-4) << "offset " << f.offset.x << " scale " << f.scale;
  }
}

TEST(Warp, PointsBehindOrOnTheCameraPlaneAreNotVisible) {
  Camera cam = make({{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90.0}, 100, 100);
  EXPECT_TRUE(project(cam, {0, 0, -1}).in_front);
  EXPECT_FALSE(project(cam, {0, 0, 1}).in_front);  // behind
  EXPECT_FALSE(project(cam, {1, 1, 0}).in_front);  // on the camera plane (c = 0)
  EXPECT_FALSE(project(cam, {0, 0, 0}).in_front);  // the eye itself
  EXPECT_FALSE(project(cam, {1e-300, 0, 1e-320}).in_front);
  // A destination looking away from the whole scene gets no pixel at all, never wrapped
  // ones (a behind point's a/c, b/c can land inside the image).
  Camera src = make(testdata::view(1));
  Rendered r = testdata::render(src, DepthKind::kZ);
  Image disp = disparity_map(src, r.depth, DepthKind::kZ, 1.0);
  LookAt away = testdata::view(1);
  away.target = away.eye + (away.eye - away.target);
  Camera back = make(away);
  DepthBuffer buf(back.width, back.height);
  SplatStats s = splat_depth(warp_matrix(src, glm::dmat4(1.0), back), disp, buf);
  EXPECT_EQ(s.pixels_landed, 0u);
}

TEST(Warp, NoDataDepthNeverWarps) {
  Camera cam = make({{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 60.0}, 8, 1);
  Image depth(8, 1, 1);
  const float inf = std::numeric_limits<float>::infinity();
  const float vals[8] = {0.f, -1.f, std::nanf(""), inf, -inf, 2.f, 1e-30f, 5.f};
  for (int i = 0; i < 8; ++i) depth.at(i, 0) = vals[i];
  for (DepthKind kind : {DepthKind::kZ, DepthKind::kRange}) {
    Image disp = disparity_map(cam, depth, kind, 1.0);
    std::vector<int> warped;
    for_each_warped_pixel(warp_matrix(cam, glm::dmat4(1.0), cam), disp, 0, 1,
                          [&](int i, int, double, double, double) { warped.push_back(i); });
    // 1e-30 is a valid (tiny) depth: its disparity 1e30 still fits a float.
    EXPECT_EQ(warped, (std::vector<int>{5, 6, 7}));
  }
  // depth_max marks far values (Blender's 1e10 background) and +Inf as sky: drawn at
  // kSkyDisparity, behind everything; the rest as without it (NaN and negatives no data).
  Image disp = disparity_map(cam, depth, DepthKind::kZ, 1.0, 4.0);
  EXPECT_EQ(disp.at(7, 0), kSkyDisparity);
  EXPECT_EQ(disp.at(3, 0), kSkyDisparity);
  EXPECT_TRUE(is_sky(disp.at(7, 0)));
  EXPECT_GT(disp.at(5, 0), 0.f);
  EXPECT_FALSE(is_sky(disp.at(5, 0)));
  for (int i : {0, 1, 2, 4}) EXPECT_EQ(disp.at(i, 0), 0.f) << i;
}

TEST(Warp, IncrementalRowsEqualDirectProjection) {
  Camera src = make(testdata::view(0), 200, 150), dst = make(testdata::view(2), 200, 150);
  Rendered r = testdata::render(src, DepthKind::kZ);
  Image disp = disparity_map(src, r.depth, DepthKind::kZ, 1.0);
  glm::dmat4 A = warp_matrix(src, glm::dmat4(1.0), dst);
  double worst = 0;
  for_each_warped_pixel(A, disp, 0, disp.height, [&](int i, int j, double x, double y, double d) {
    Projected p = project_h(A, glm::dvec4(pixel_center(i), pixel_center(j), 1.0, disp.at(i, j)));
    worst = std::max({worst, std::abs(p.x - x), std::abs(p.y - y), std::abs(p.z - 1.0 / d)});
  });
  EXPECT_LT(worst, 1e-9);
}

TEST(Warp, ObjectTransformMovesThePoints) {
  // world_from_object = translation T: warping with M equals projecting (point + T).
  Camera src = make(testdata::view(0)), dst = make(testdata::view(1));
  Rendered r = testdata::render(src, DepthKind::kRange);
  Image disp = disparity_map(src, r.depth, DepthKind::kRange, 1.0);
  glm::dmat4 M(1.0);
  M[3] = glm::dvec4(0.3, -0.2, 0.5, 1.0);
  double worst = 0;
  for_each_warped_pixel(warp_matrix(src, M, dst), disp, 0, disp.height,
                        [&](int i, int j, double x, double y, double) {
                          glm::dvec3 p =
                              world_point(src, pixel_center(i), pixel_center(j), disp.at(i, j));
                          Projected q = project(dst, p + glm::dvec3(0.3, -0.2, 0.5));
                          worst = std::max({worst, std::abs(q.x - x), std::abs(q.y - y)});
                        });
  EXPECT_LT(worst, 1e-6);
}

TEST(Warp, SplatKeepsNearestAndIsDeterministic) {
  Camera a = make(testdata::view(0), 128, 96), b = make(testdata::view(2), 128, 96);
  Camera d = make(testdata::view(1), 128, 96);
  Image da, db;
  {
    Rendered ra = testdata::render(a, DepthKind::kZ), rb = testdata::render(b, DepthKind::kZ);
    da = disparity_map(a, ra.depth, DepthKind::kZ, 1.0);
    db = disparity_map(b, rb.depth, DepthKind::kZ, 1.0);
  }
  auto run = [&] {
    DepthBuffer buf(d.width, d.height);
    splat_depth(warp_matrix(a, glm::dmat4(1.0), d), da, buf);
    splat_depth(warp_matrix(b, glm::dmat4(1.0), d), db, buf);
    return buf;
  };
  DepthBuffer one = run(), two = run();
  EXPECT_EQ(one.disparity, two.disparity);
  // Order-independent: splatting b before a gives the same buffer.
  DepthBuffer swapped(d.width, d.height);
  splat_depth(warp_matrix(b, glm::dmat4(1.0), d), db, swapped);
  splat_depth(warp_matrix(a, glm::dmat4(1.0), d), da, swapped);
  EXPECT_EQ(one.disparity, swapped.disparity);
  // Every landed point is accounted for: the buffer equals a scalar reference z-test over
  // for_each_warped_pixel (same arithmetic).
  DepthBuffer ref(d.width, d.height);
  for (auto [cam, dm] : {std::pair{&a, &da}, std::pair{&b, &db}}) {
    for_each_warped_pixel(warp_matrix(*cam, glm::dmat4(1.0), d), *dm, 0, dm->height,
                          [&](int, int, double x, double y, double disp) {
                            if (!(x >= 0 && x < d.width && y >= 0 && y < d.height)) return;
                            float& z = ref.disparity[std::size_t(int(y)) * d.width + int(x)];
                            z = std::max(z, float(disp));
                          });
  }
  EXPECT_EQ(one.disparity, ref.disparity);
  // Threaded: bit-identical for 1, 2, 3 and 7 threads.
  for (int threads : {1, 2, 3, 7}) {
    DepthBuffer par(d.width, d.height);
    ThreadPool pool(threads);
    SplatStats s = splat_depth(
        {{warp_matrix(a, glm::dmat4(1.0), d), &da}, {warp_matrix(b, glm::dmat4(1.0), d), &db}}, par,
        pool, threads);
    EXPECT_EQ(par.disparity, one.disparity) << threads << " threads";
    EXPECT_GT(s.pixels_landed, 0u);
  }
  // Every filled pixel holds the nearest surface: compare with the analytic z of the
  // display ray through the landed point's pixel (loose: points are not at pixel centers).
  Rendered truth = testdata::render(d, DepthKind::kZ);
  int filled = 0, close = 0;
  for (int j = 0; j < d.height; ++j) {
    for (int i = 0; i < d.width; ++i) {
      float disp = one.disparity[std::size_t(j) * d.width + i];
      if (disp <= 0 || truth.depth.at(i, j) <= 0) continue;
      ++filled;
      close += std::abs(1.0 / disp - truth.depth.at(i, j)) < 0.05 * truth.depth.at(i, j);
    }
  }
  EXPECT_GT(filled, d.width * d.height / 2);
  EXPECT_GT(close, filled * 95 / 100);
}

}  // namespace
}  // namespace ibr
