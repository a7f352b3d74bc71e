// normals_from_z (thesis §6.3.1) against closed-form z-buffers: planes facing the camera,
// tilted and grazing, a sphere, a sphere in front of a plane (the threshold at silhouettes),
// holes, borders, a scene 1e5 units from the origin (docs/design.md §8), thread-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>

#include "core/conventions.hpp"
#include "render/normals.hpp"
#include "support/test_context.hpp"

namespace ibr {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Plane {
  glm::dvec3 point, normal;  // normal: unit
};
struct Sphere {
  glm::dvec3 center;
  double radius;
};

// A closed-form display z-buffer with the analytic normal (facing the camera) and the object
// (-1 none, 0 plane, 1 sphere) of every pixel.
struct Truth {
  Image z;
  std::vector<glm::dvec3> normal;
  std::vector<int> object;
  int at(int i, int j) const { return object[std::size_t(j) * z.width + i]; }
};

Truth cast(const Camera& cam, const std::optional<Plane>& plane,
           const std::optional<Sphere>& sphere) {
  Truth t;
  t.z = Image(cam.width, cam.height, 1);
  t.normal.assign(std::size_t(cam.width) * cam.height, glm::dvec3(0.0));
  t.object.assign(std::size_t(cam.width) * cam.height, -1);
  for (int j = 0; j < cam.height; ++j) {
    for (int i = 0; i < cam.width; ++i) {
      // eye + s r with canonical P: the parameter s is the z-depth.
      const glm::dvec3 r = cam.ray(pixel_center(i), pixel_center(j));
      double best = std::numeric_limits<double>::infinity();
      glm::dvec3 n(0.0);
      int obj = -1;
      if (plane) {
        const double denom = glm::dot(plane->normal, r);
        const double s = glm::dot(plane->normal, plane->point - cam.eyep) / denom;
        if (denom != 0 && s > 0 && s < best) {
          best = s;
          n = denom < 0 ? plane->normal : -plane->normal;
          obj = 0;
        }
      }
      if (sphere) {
        const glm::dvec3 oc = cam.eyep - sphere->center;
        const double a = glm::dot(r, r), b = glm::dot(oc, r);
        const double c = glm::dot(oc, oc) - sphere->radius * sphere->radius;
        const double disc = b * b - a * c;
        if (disc >= 0) {
          const double s = (-b - std::sqrt(disc)) / a;
          if (s > 0 && s < best) {
            best = s;
            n = (oc + s * r) / sphere->radius;
            obj = 1;
          }
        }
      }
      if (obj < 0) continue;
      t.z.at(i, j) = float(best);
      t.normal[std::size_t(j) * cam.width + i] = glm::normalize(n);
      t.object[std::size_t(j) * cam.width + i] = obj;
    }
  }
  return t;
}

Camera look(glm::dvec3 eye, glm::dvec3 target, double fov, int w = 256, int h = 256,
            glm::dvec3 up = {0, 1, 0}) {
  return *camera_from_look_at(LookAt{eye, target, up, fov}, w, h);
}

double angle_deg(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / kPi;
}

glm::dvec3 at(const NormalMap& m, int i, int j) {
  return glm::dvec3(m.n[std::size_t(j) * m.width + i]);
}

bool is_zero(const glm::vec3& v) {
  return v.x == 0 && v.y == 0 && v.z == 0;
}

struct Errors {
  double mean = 0, max = 0;
  std::size_t count = 0, missing = 0;  // compared; wanted but without a normal
};

// Errors over the pixels that `use` selects (all with truth when empty).
template <class Use>
Errors errors(const NormalMap& m, const Truth& t, Use use) {
  Errors e;
  double sum = 0;
  for (int j = 0; j < m.height; ++j) {
    for (int i = 0; i < m.width; ++i) {
      if (t.at(i, j) < 0 || !use(i, j)) continue;
      const glm::dvec3 n = at(m, i, j);
      if (n == glm::dvec3(0.0)) {
        ++e.missing;
        continue;
      }
      const double a = angle_deg(n, t.normal[std::size_t(j) * m.width + i]);
      sum += a;
      e.max = std::max(e.max, a);
      ++e.count;
    }
  }
  e.mean = e.count ? sum / e.count : 0;
  return e;
}
Errors errors(const NormalMap& m, const Truth& t) {
  return errors(m, t, [](int, int) { return true; });
}

// Every normal is unit and faces the camera: n . (eye - point) > 0.
void expect_unit_facing(const NormalMap& m, const Camera& cam, const Image& z) {
  int bad = 0;
  for (int j = 0; j < m.height; ++j) {
    for (int i = 0; i < m.width; ++i) {
      const glm::dvec3 n = at(m, i, j);
      if (n == glm::dvec3(0.0)) continue;
      const glm::dvec3 to_eye = -double(z.at(i, j)) * cam.ray(pixel_center(i), pixel_center(j));
      bad += !(std::abs(glm::length(n) - 1) < 1e-5 && glm::dot(n, to_eye) > 0);
    }
  }
  EXPECT_EQ(bad, 0);
}

// A plane through `target` whose normal is the view direction rotated by `deg` about `axis`.
Plane tilted(const Camera& cam, glm::dvec3 target, glm::dvec3 axis, double deg) {
  const glm::dvec3 v = glm::normalize(cam.eyep - target), k = glm::normalize(axis);
  const double a = deg * kPi / 180;
  const glm::dvec3 n =
      v * std::cos(a) + glm::cross(k, v) * std::sin(a) + k * glm::dot(k, v) * (1 - std::cos(a));
  return Plane{target, glm::normalize(n)};
}

TEST(Normals, PlaneFacingTheCamera) {
  const Camera cam = look({0, 0, 5}, {0, 0, 0}, 60);
  const Truth t = cast(cam, Plane{{0, 0, 0}, {0, 0, 1}}, std::nullopt);
  const NormalMap m = normals_from_z(t.z, cam, testdata::pool());
  ASSERT_EQ(m.width, 256);
  ASSERT_EQ(m.height, 256);
  ASSERT_EQ(m.n.size(), 256u * 256u);
  const Errors e = errors(m, t);
  std::printf("facing plane: mean error %.2e deg, max %.2e deg over %zu pixels\n", e.mean, e.max,
              e.count);
  EXPECT_EQ(e.missing, 0u);  // border pixels included
  EXPECT_LE(e.mean, 1.0);
  EXPECT_LE(e.max, 0.01);
  expect_unit_facing(m, cam, t.z);
}

TEST(Normals, TiltedPlanes) {
  const Camera cam = look({1, 2, 6}, {0, 0.5, 0}, 50, 200, 160);
  const glm::dvec3 target(0, 0.5, 0);
  const std::pair<glm::dvec3, double> tilts[] = {
      {{0, 1, 0}, 30}, {{1, 0, 0}, -45}, {{1, 1, 0}, 50}, {{1, -2, 0.3}, 40}};
  for (const auto& [axis, deg] : tilts) {
    const Plane p = tilted(cam, target, axis, deg);
    const Truth t = cast(cam, p, std::nullopt);
    const NormalMap m = normals_from_z(t.z, cam, testdata::pool());
    const Errors e = errors(m, t);
    std::printf("plane tilted %g deg: mean error %.2e deg, max %.2e deg over %zu pixels\n", deg,
                e.mean, e.max, e.count);
    EXPECT_EQ(e.missing, 0u) << deg;
    EXPECT_LE(e.mean, 1.0) << deg;
    EXPECT_LE(e.max, 0.05) << deg;
    expect_unit_facing(m, cam, t.z);
  }
}

// Pixels of `object` whose (2r+1)^2 neighbourhood is all `object`.
auto inside(const Truth& t, int object, int r) {
  return [&t, object, r](int i, int j) {
    for (int dj = -r; dj <= r; ++dj) {
      for (int di = -r; di <= r; ++di) {
        const int x = i + di, y = j + dj;
        if (x < 0 || y < 0 || x >= t.z.width || y >= t.z.height || t.at(x, y) != object) {
          return false;
        }
      }
    }
    return true;
  };
}

// Pixels of `object` with a 4-neighbour of object `other`.
auto next_to(const Truth& t, int object, int other) {
  return [&t, object, other](int i, int j) {
    if (t.at(i, j) != object) return false;
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& o : d) {
      const int x = i + o[0], y = j + o[1];
      if (x >= 0 && y >= 0 && x < t.z.width && y < t.z.height && t.at(x, y) == other) return true;
    }
    return false;
  };
}

TEST(Normals, Sphere) {
  const Camera cam = look({0.3, 0.2, 6}, {0, 0, 0}, 40);
  const Truth t = cast(cam, std::nullopt, Sphere{{0, 0, 0}, 1.5});
  const NormalMap m = normals_from_z(t.z, cam, testdata::pool());
  const Errors e = errors(m, t, inside(t, 1, 2));
  const Errors all = errors(m, t);
  std::printf(
      "sphere: mean error %.3f deg (max %.3f) over %zu pixels >= 2 px inside the silhouette; "
      "all sphere pixels: mean %.3f deg, %zu without a normal\n",
      e.mean, e.max, e.count, all.mean, all.missing);
  EXPECT_GT(e.count, 10000u);
  EXPECT_EQ(e.missing, 0u);
  EXPECT_LE(e.mean, 1.0);
  // The background is holes: no normal there.
  int background_with_normal = 0;
  for (int j = 0; j < 256; ++j) {
    for (int i = 0; i < 256; ++i)
      background_with_normal += t.at(i, j) < 0 && !is_zero(m.n[j * 256 + i]);
  }
  EXPECT_EQ(background_with_normal, 0);
  expect_unit_facing(m, cam, t.z);
}

TEST(Normals, SphereInFrontOfPlane) {
  const Camera cam = look({0.3, 0.2, 6}, {0, 0, 0}, 40);
  const Plane plane{{0, 0, -2}, {0, 0, 1}};
  const Sphere sphere{{0, 0, 0}, 1.5};
  const Truth t = cast(cam, plane, sphere);
  const NormalMap m = normals_from_z(t.z, cam, testdata::pool());
  // The threshold keeps the plane out of the sphere's normals: they are those of the sphere
  // alone (its background holes), bit for bit, silhouette included.
  const NormalMap alone = normals_from_z(cast(cam, std::nullopt, sphere).z, cam, testdata::pool());
  int differ = 0;
  for (std::size_t k = 0; k < m.n.size(); ++k) differ += t.object[k] == 1 && m.n[k] != alone.n[k];
  EXPECT_EQ(differ, 0);
  const Errors sphere_edge = errors(m, t, next_to(t, 1, 0));
  const Errors plane_edge = errors(m, t, next_to(t, 0, 1));
  const Errors sphere_in = errors(m, t, inside(t, 1, 2));
  // Without the threshold the skins between sphere and plane bend the plane's normals.
  const NormalMap loose = normals_from_z(t.z, cam, testdata::pool(), 1e30);
  const Errors sphere_edge_loose = errors(loose, t, next_to(t, 1, 0));
  const Errors plane_edge_loose = errors(loose, t, next_to(t, 0, 1));
  // The silhouette pixels' error is that of one-sided differences where the sphere's normal
  // turns by ~10 degrees per pixel, not the plane's: the same with the plane removed.
  std::printf(
      "sphere in front of plane: silhouette sphere pixels mean %.2f deg (max %.2f, %zu pixels, "
      "%zu without a normal), plane pixels next to them mean %.2e deg (max %.2e, %zu); sphere "
      ">= 2 px inside %.3f deg; without the threshold: %.2f deg and %.1f deg\n",
      sphere_edge.mean, sphere_edge.max, sphere_edge.count, sphere_edge.missing, plane_edge.mean,
      plane_edge.max, plane_edge.count, sphere_in.mean, sphere_edge_loose.mean,
      plane_edge_loose.mean);
  EXPECT_GT(sphere_edge.count, 100u);
  EXPECT_LE(sphere_edge.missing, sphere_edge.count / 10);
  EXPECT_LE(sphere_edge.mean, 10.0);
  EXPECT_GT(plane_edge.count, 100u);
  EXPECT_EQ(plane_edge.missing, 0u);
  EXPECT_LE(plane_edge.max, 0.01);
  EXPECT_GT(plane_edge_loose.mean, 10.0);
  EXPECT_LE(sphere_in.mean, 1.0);
  expect_unit_facing(m, cam, t.z);
}

// The grazing scene: a plane at 80 degrees to the view direction (narrow field so that the
// whole view stays within 75..85 degrees), and the same scene `offset` away.
struct Grazing {
  Camera cam;
  Truth truth;
};
Grazing grazing(const glm::dvec3& offset) {
  const glm::dvec3 eye = glm::dvec3(0.5, 1, 8) + offset, target = glm::dvec3(0, 0, 0) + offset;
  Grazing g{look(eye, target, 10), {}};
  g.truth = cast(g.cam, tilted(g.cam, target, {0.3, 1, 0}, 80), std::nullopt);
  return g;
}

TEST(Normals, GrazingPlaneAndFarFromTheOrigin) {
  const Grazing near = grazing({0, 0, 0});
  const NormalMap m = normals_from_z(near.truth.z, near.cam, testdata::pool());
  const Errors e = errors(m, near.truth);
  std::printf("plane at 80 deg: mean error %.2e deg, max %.2e deg over %zu pixels\n", e.mean, e.max,
              e.count);
  EXPECT_EQ(e.missing, 0u);
  EXPECT_LE(e.max, 0.1);

  // Camera and geometry 1e5 units away (docs/design.md §8): the same normals.
  const Grazing far = grazing({1e5, -4e4, 1e5});
  const NormalMap mf = normals_from_z(far.truth.z, far.cam, testdata::pool());
  const Errors ef = errors(mf, far.truth);
  double worst = 0;
  int pattern = 0;
  for (std::size_t k = 0; k < m.n.size(); ++k) {
    pattern += is_zero(m.n[k]) != is_zero(mf.n[k]);
    if (!is_zero(m.n[k]) && !is_zero(mf.n[k])) {
      worst = std::max(worst, angle_deg(glm::dvec3(m.n[k]), glm::dvec3(mf.n[k])));
    }
  }
  std::printf(
      "plane at 80 deg, 1e5 units away: mean error %.2e deg, max %.2e deg; max difference to "
      "the scene at the origin %.2e deg\n",
      ef.mean, ef.max, worst);
  EXPECT_EQ(pattern, 0);
  EXPECT_EQ(ef.missing, 0u);
  EXPECT_LE(ef.max, 0.1);
  EXPECT_LE(worst, 0.1);

  // The sphere in front of the plane, 1e5 units away: the same map too.
  const glm::dvec3 off(-7e4, 3e4, 1e5);
  const Camera c0 = look({0.3, 0.2, 6}, {0, 0, 0}, 40), c1 = look(c0.eyep + off, off, 40);
  const Truth t0 = cast(c0, Plane{{0, 0, -2}, {0, 0, 1}}, Sphere{{0, 0, 0}, 1.5});
  const Truth t1 = cast(c1, Plane{off + glm::dvec3(0, 0, -2), {0, 0, 1}}, Sphere{off, 1.5});
  const NormalMap m0 = normals_from_z(t0.z, c0, testdata::pool()),
                  m1 = normals_from_z(t1.z, c1, testdata::pool());
  worst = 0;
  pattern = 0;
  for (std::size_t k = 0; k < m0.n.size(); ++k) {
    pattern += is_zero(m0.n[k]) != is_zero(m1.n[k]);
    if (!is_zero(m0.n[k]) && !is_zero(m1.n[k])) {
      worst = std::max(worst, angle_deg(glm::dvec3(m0.n[k]), glm::dvec3(m1.n[k])));
    }
  }
  std::printf("sphere and plane 1e5 units away: max difference %.2e deg\n", worst);
  EXPECT_EQ(pattern, 0);
  EXPECT_LE(worst, 0.1);
}

TEST(Normals, ThresholdIsRelativeToDepth) {
  // The same view of the same scene in units 1000 times smaller: the same normals.
  const Camera c0 = look({0.3, 0.2, 6}, {0, 0, 0}, 40), c1 = look(c0.eyep * 1e-3, {0, 0, 0}, 40);
  const Truth t0 = cast(c0, Plane{{0, 0, -2}, {0, 0, 1}}, Sphere{{0, 0, 0}, 1.5});
  const Truth t1 = cast(c1, Plane{{0, 0, -2e-3}, {0, 0, 1}}, Sphere{{0, 0, 0}, 1.5e-3});
  const NormalMap m0 = normals_from_z(t0.z, c0, testdata::pool()),
                  m1 = normals_from_z(t1.z, c1, testdata::pool());
  int pattern = 0;
  double worst = 0;
  for (std::size_t k = 0; k < m0.n.size(); ++k) {
    pattern += is_zero(m0.n[k]) != is_zero(m1.n[k]);
    if (!is_zero(m0.n[k]) && !is_zero(m1.n[k])) {
      worst = std::max(worst, angle_deg(glm::dvec3(m0.n[k]), glm::dvec3(m1.n[k])));
    }
  }
  EXPECT_EQ(pattern, 0);
  EXPECT_LE(worst, 0.01);
}

TEST(Normals, HolesAndBorders) {
  const Camera cam = look({0, 0, 5}, {0, 0, 0}, 60, 64, 48);
  const Plane p = tilted(cam, {0, 0, 0}, {1, 1, 0}, 40);
  Truth t = cast(cam, p, std::nullopt);
  auto truth = [&](int i, int j) { return t.normal[std::size_t(j) * 64 + i]; };
  // Holes of every kind: 0, negative, NaN, infinity.
  t.z.at(10, 10) = 0;
  t.z.at(20, 10) = -1;
  t.z.at(30, 10) = std::numeric_limits<float>::quiet_NaN();
  t.z.at(40, 10) = std::numeric_limits<float>::infinity();
  // An isolated pixel: its 4-neighbours are holes.
  for (auto [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) t.z.at(30 + di, 30 + dj) = 0;
  // A pixel with a single neighbour (e): one vector, no pair.
  for (auto [di, dj] : {std::pair{-1, 0}, {0, 1}, {0, -1}}) t.z.at(50 + di, 30 + dj) = 0;
  const NormalMap m = normals_from_z(t.z, cam, testdata::pool());
  for (int i : {10, 20, 30, 40}) EXPECT_TRUE(is_zero(m.n[10 * 64 + i])) << i;
  EXPECT_TRUE(is_zero(m.n[30 * 64 + 30]));
  EXPECT_TRUE(is_zero(m.n[30 * 64 + 50]));
  // The neighbours of holes keep the plane normal from their other pairs.
  for (auto [i, j] : {std::pair{11, 10}, {9, 10}, {10, 11}, {10, 9}, {41, 10}, {31, 10}}) {
    EXPECT_LE(angle_deg(at(m, i, j), truth(i, j)), 0.01) << i << "," << j;
  }
  // Border pixels, corners included, get normals.
  for (auto [i, j] :
       {std::pair{0, 0}, {63, 0}, {0, 47}, {63, 47}, {0, 20}, {63, 20}, {20, 0}, {20, 47}}) {
    EXPECT_LE(angle_deg(at(m, i, j), truth(i, j)), 0.01) << i << "," << j;
  }
  // An all-hole buffer and an empty one.
  const NormalMap none = normals_from_z(Image(8, 8, 1, 0.f), cam, testdata::pool());
  for (const glm::vec3& n : none.n) EXPECT_TRUE(is_zero(n));
  EXPECT_TRUE(normals_from_z(Image(), cam, testdata::pool()).n.empty());
}

TEST(Normals, MirroredCameraStillFacesTheCamera) {
  const Camera c = look({1, 0.5, 5}, {0, 0, 0}, 50, 128, 96);
  glm::dmat3 P = c.P;
  P[2] += P[0] * double(c.width);  // x -> width - x: the same rays, mirrored, det P < 0
  P[0] = -P[0];
  const Camera mirrored = *camera_from_eyep_P(c.eyep, P, c.width, c.height);
  ASSERT_LT(glm::determinant(mirrored.P), 0);
  const Truth t = cast(mirrored, std::nullopt, Sphere{{0, 0, 0}, 1.2});
  const NormalMap m = normals_from_z(t.z, mirrored, testdata::pool());
  const Errors e = errors(m, t, inside(t, 1, 2));
  EXPECT_GT(e.count, 1000u);
  EXPECT_LE(e.mean, 1.0);
  expect_unit_facing(m, mirrored, t.z);
}

TEST(Normals, IndependentOfThreadCount) {
  const Camera cam = look({0.3, 0.2, 6}, {0, 0, 0}, 40, 257, 203);
  const Truth t = cast(cam, Plane{{0, 0, -2}, {0, 0, 1}}, Sphere{{0, 0, 0}, 1.5});
  const NormalMap one = normals_from_z(t.z, cam, testdata::pool(), kDefaultNormalThreshold, 1);
  for (int threads : {0, 2, 3, 8}) {
    const NormalMap m =
        normals_from_z(t.z, cam, testdata::pool(), kDefaultNormalThreshold, threads);
    ASSERT_EQ(m.n.size(), one.n.size());
    EXPECT_EQ(std::memcmp(m.n.data(), one.n.data(), m.n.size() * sizeof(glm::vec3)), 0) << threads;
  }
}

}  // namespace
}  // namespace ibr
