// ibr-synth: mesh integrity of every scene, the required objects, the Utah teapot's data
// and proportions, shading and orientation of the primitives, object removal, and the
// reference views (three camera forms of one look-at camera that sees the scene).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "synth/depth_noise.hpp"
#include "synth/mesh_builder.hpp"
#include "synth/scenes.hpp"
#include "synth/synth.hpp"
#include "synth/teapot.hpp"
#include "warp/warp.hpp"

namespace ibr::synth {
namespace {

Scene scene_or_die(const std::string& name) {
  auto s = make_scene(name);
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? std::move(*s) : Scene{};
}

std::uint16_t id_of(const Scene& s, const std::string& name) {
  for (const Object& o : s.objects) {
    if (o.name == name) return o.id;
  }
  return 0;
}

std::size_t triangles_of(const Scene& s, std::uint16_t id) {
  std::size_t n = 0;
  for (std::size_t t = 0; t < s.mesh.indices.size(); t += 3)
    n += s.mesh.objects[s.mesh.indices[t]] == id;
  return n;
}

struct Box3 {
  glm::dvec3 lo{1e300}, hi{-1e300};
  glm::dvec3 size() const { return hi - lo; }
};

Box3 bounds_of(const Scene& s, const std::set<std::uint16_t>& ids) {
  Box3 b;
  for (std::uint32_t i : s.mesh.indices) {
    if (!ids.count(s.mesh.objects[i])) continue;
    b.lo = glm::min(b.lo, s.mesh.positions[i]);
    b.hi = glm::max(b.hi, s.mesh.positions[i]);
  }
  return b;
}

// Signed volume enclosed by an object's triangles about `origin` (> 0: facing outward).
double signed_volume(const Mesh& m, std::uint16_t id, const glm::dvec3& origin) {
  double v = 0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    if (m.objects[m.indices[t]] != id) continue;
    glm::dvec3 a = m.positions[m.indices[t]] - origin, b = m.positions[m.indices[t + 1]] - origin,
               c = m.positions[m.indices[t + 2]] - origin;
    v += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return v;
}

const std::map<std::string, std::vector<std::string>> kRequired = {
    {"dining",
     {"floor", "table", "plate0", "plate1", "plate2", "chair0", "chair1", "lamp", "cup", "vase"}},
    {"teapot", {"body", "lid", "handle", "spout", "ground", "wall"}},
    {"statue", {"pedestal", "body", "head", "ground"}},
    {"office", {"floor", "desk", "computer", "chair", "shelf", "books"}},
};

TEST(Synth, SceneNamesAndUnknownScene) {
  EXPECT_EQ(scene_names(), (std::vector<std::string>{"dining", "teapot", "statue", "office"}));
  auto s = make_scene("kitchen");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message,
            "unknown scene \"kitchen\" (scenes: dining, teapot, statue, office)");
}

TEST(Synth, EverySceneIsAWellFormedMesh) {
  for (const std::string& name : scene_names()) {
    SCOPED_TRACE(name);
    Scene s = scene_or_die(name);
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.units, "m");
    const Mesh& m = s.mesh;
    const std::size_t nv = m.positions.size();
    ASSERT_GT(nv, 0u);
    EXPECT_EQ(m.colors.size(), nv);
    EXPECT_EQ(m.patterns.size(), nv);
    EXPECT_EQ(m.objects.size(), nv);
    ASSERT_EQ(m.indices.size() % 3, 0u);
    EXPECT_LE(m.indices.size() / 3, 200000u);
    for (std::uint32_t i : m.indices) ASSERT_LT(i, nv);
    for (std::size_t v = 0; v < nv; ++v) {
      const glm::dvec3& p = m.positions[v];
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << v;
      const glm::vec3& c = m.colors[v];
      ASSERT_TRUE(c.r >= 0 && c.g >= 0 && c.b >= 0 && c.r <= 1 && c.g <= 1 && c.b <= 1) << v;
      ASSERT_LE(m.patterns[v], 3);
      ASSERT_GE(m.objects[v], 1);
      ASSERT_LE(m.objects[v], s.objects.size());
    }
    std::set<std::string> names;
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      EXPECT_EQ(s.objects[k].id, k + 1);
      EXPECT_TRUE(names.insert(s.objects[k].name).second) << "duplicate " << s.objects[k].name;
      EXPECT_GT(triangles_of(s, s.objects[k].id), 0u) << s.objects[k].name;
    }
    for (const std::string& req : kRequired.at(name)) EXPECT_TRUE(names.count(req)) << req;
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      ASSERT_EQ(m.objects[m.indices[t]], m.objects[m.indices[t + 1]]);
      ASSERT_EQ(m.objects[m.indices[t]], m.objects[m.indices[t + 2]]);
    }
    // Closed parts face outward: no object encloses a negative volume.
    for (const Object& o : s.objects) {
      Box3 b = bounds_of(s, {o.id});
      EXPECT_GE(signed_volume(m, o.id, 0.5 * (b.lo + b.hi)), -1e-9) << o.name;
    }
    std::printf("[ scene    ] %-7s %7zu triangles %7zu vertices, objects:", name.c_str(),
                m.indices.size() / 3, nv);
    for (const Object& o : s.objects) std::printf(" %s", o.name.c_str());
    std::printf("\n");
  }
}

TEST(Synth, TeapotDataIsNewells) {
  const auto& patches = teapot_patches();
  const auto& verts = teapot_vertices();
  std::set<int> used;
  for (const TeapotPatch& p : patches) {
    for (int i : p.cp) {
      ASSERT_GE(i, 1);
      ASSERT_LE(i, 306);
      used.insert(i);
    }
  }
  EXPECT_EQ(used.size(), 302u);  // all but the four near-pole points 205, 206, 216, 223
  for (int unused : {205, 206, 216, 223}) EXPECT_FALSE(used.count(unused));
  auto at = [&](int patch, int k) { return verts[patches[patch].cp[k] - 1]; };
  // Rim, body, lid and bottom: four quarter turns about z of one patch each.
  for (int first : {0, 4, 8, 20, 24, 28}) {
    double turn = first == 28 ? 1.0 : -1.0;  // the bottom runs the other way round
    for (int q = 0; q < 3; ++q) {
      for (int k = 0; k < 16; ++k) {
        glm::dvec3 a = at(first + q, k), b = at(first + q + 1, k);
        EXPECT_EQ(b, glm::dvec3(-turn * a.y, turn * a.x, a.z)) << first + q << " cp " << k;
      }
    }
  }
  // Handle and spout: the second patch of each pair mirrors the first in y.
  for (int first : {12, 14, 16, 18}) {
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) {
        glm::dvec3 a = at(first, 4 * j + 3 - i), b = at(first + 1, 4 * j + i);
        EXPECT_EQ(b, glm::dvec3(a.x, -a.y, a.z)) << first << " cp " << 4 * j + i;
      }
    }
  }
}

TEST(Synth, TeapotTessellationAndProportions) {
  Scene s = scene_or_die("teapot");
  const int n = 12;
  std::size_t total = 0;
  std::map<std::string, std::size_t> expect = {
      {"body", 16}, {"lid", 8}, {"handle", 4}, {"spout", 4}};  // patches per part
  for (const auto& [part, patches] : expect) {
    EXPECT_EQ(triangles_of(s, id_of(s, part)), patches * 2 * n * n) << part;
    total += triangles_of(s, id_of(s, part));
  }
  EXPECT_EQ(total, 32u * 2 * n * n);
  std::set<std::uint16_t> pot = {id_of(s, "body"), id_of(s, "lid"), id_of(s, "handle"),
                                 id_of(s, "spout")};
  Box3 b = bounds_of(s, pot);
  const double k = 1.5 / 3.15;
  EXPECT_NEAR(b.lo.y, 0.0, 1e-12);         // stands on the ground
  EXPECT_NEAR(b.hi.y, 1.5, 1e-12);         // the lid knob's top
  EXPECT_NEAR(b.size().z, 4.0 * k, 1e-9);  // the body's widest circle, radius 2
  EXPECT_NEAR(b.lo.x, -3.0 * k, 1e-12);    // the handle's outer corner (-3, 0, 1.8)
  std::printf("[ teapot   ] bounds (%.4f %.4f %.4f)..(%.4f %.4f %.4f) in Newell units\n",
              b.lo.x / k, b.lo.y / k, b.lo.z / k, b.hi.x / k, b.hi.y / k, b.hi.z / k);
  EXPECT_NEAR(b.hi.x / k, 3.434, 0.005);  // the spout's tip (the classic bounding box)
  // Lid above the rim, spout right of the body, handle left of it.
  Box3 lid = bounds_of(s, {id_of(s, "lid")}), spout = bounds_of(s, {id_of(s, "spout")}),
       handle = bounds_of(s, {id_of(s, "handle")});
  EXPECT_GT(lid.lo.y, 2.39 * k);
  EXPECT_GT(spout.lo.x, 1.69 * k);
  EXPECT_LT(handle.hi.x, -1.49 * k);
  // Patches face outward: positive enclosed volume for the body, close to a solid of
  // revolution of radius ~1.8 and height 2.4 (about 20 units^3 in Newell's scale).
  double vol = signed_volume(s.mesh, id_of(s, "body"), {0, 0.75, 0}) / (k * k * k);
  EXPECT_GT(vol, 15.0);
  EXPECT_LT(vol, 30.0);
  EXPECT_GT(signed_volume(s.mesh, id_of(s, "lid"), {0, 1.3, 0}), 0.0);
  // The dining room's teapot is about 0.3 tall and stands on the table (0.75).
  Scene d = scene_or_die("dining");
  Box3 dp = bounds_of(d, {id_of(d, "teapot")});
  EXPECT_NEAR(dp.size().y, 0.3, 1e-9);
  EXPECT_NEAR(dp.lo.y, 0.751, 1e-9);
}

TEST(Synth, ShadingIsLambertUnderTheFixedLight) {
  Mesh m;
  Part p;
  p.object = 1;
  p.albedo = glm::vec3(1.0f);
  add_box(m, p, {0, 0, 0}, {1, 1, 1});
  ASSERT_EQ(m.indices.size(), 36u);
  glm::dvec3 L = glm::normalize(glm::dvec3(0.4, 1.0, 0.3));
  EXPECT_NEAR(glm::length(light_direction() - L), 0.0, 1e-15);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_GE(m.colors[v].r, 0.25f - 1e-6f);
    EXPECT_LE(m.colors[v].r, 1.0f + 1e-6f);
  }
  // Top face (+y, the 3rd face) and the -x face (the 2nd: unlit, ambient only).
  EXPECT_NEAR(m.colors[8].g, 0.25 + 0.75 * L.y, 1e-6);
  EXPECT_NEAR(m.colors[4].g, 0.25, 1e-6);
  EXPECT_GT(signed_volume(m, 1, {0.5, 0.5, 0.5}), 0.999);
  // A mirroring transform keeps triangles facing outward; normals follow the transform.
  Mesh mm;
  add_box(mm, p.at(scale({-1, 2, 1})), {0, 0, 0}, {1, 1, 1});
  EXPECT_NEAR(signed_volume(mm, 1, {-0.5, 1, 0.5}), 2.0, 1e-12);
  EXPECT_NEAR(mm.colors[0].g, 0.25, 1e-6);  // the +x face now faces -x
  // Closed primitives enclose their analytic volumes.
  const double pi = 3.14159265358979323846;
  struct Case {
    const char* what;
    void (*add)(Mesh&, const Part&);
    double volume, tol;
  };
  const Case cases[] = {
      {"sphere", [](Mesh& mesh, const Part& part) { add_sphere(mesh, part, 1.0, 64, 32); },
       4 * pi / 3, 0.01},
      {"cylinder", [](Mesh& mesh, const Part& part) { add_cylinder(mesh, part, 1.0, 0, 2, 128); },
       2 * pi, 0.01},
      {"cone", [](Mesh& mesh, const Part& part) { add_frustum(mesh, part, 1.0, 0, 0, 3, 128); }, pi,
       0.01},
      {"torus", [](Mesh& mesh, const Part& part) { add_torus(mesh, part, 2.0, 0.5, 128, 64); },
       2 * pi * pi * 2.0 * 0.25, 0.01},
  };
  for (const Case& c : cases) {
    Mesh pm;
    c.add(pm, p.at(rotate_x(30) * rotate_z(20)));
    EXPECT_NEAR(signed_volume(pm, 1, {0, 0, 0}) / c.volume, 1.0, c.tol) << c.what;
  }
  Mesh disk;
  add_disk(disk, p, 1.0, 16);
  EXPECT_EQ(disk.indices.size(), 16u * 3);  // a fan, no degenerate triangles
  for (std::size_t v = 0; v < disk.positions.size(); ++v)
    EXPECT_NEAR(disk.colors[v].g, 0.25 + 0.75 * L.y, 1e-6);
}

TEST(Synth, RemoveObjectDropsExactlyItsTriangles) {
  for (const std::string& name : scene_names()) {
    Scene s = scene_or_die(name);
    for (const Object& o : s.objects) {
      Scene c = s;
      std::size_t before = c.mesh.indices.size() / 3, own = triangles_of(c, o.id);
      ASSERT_TRUE(remove_object(c, o.name));
      EXPECT_EQ(c.mesh.indices.size() / 3, before - own) << name << "/" << o.name;
      EXPECT_EQ(triangles_of(c, o.id), 0u);
      for (const Object& other : s.objects) {
        if (other.id == o.id) continue;
        ASSERT_EQ(triangles_of(c, other.id), triangles_of(s, other.id));
      }
    }
  }
  Scene t = scene_or_die("teapot");
  auto st = remove_object(t, "saucer");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().message,
            "unknown object \"saucer\" in scene teapot (objects: ground, wall, body, lid, handle, "
            "spout)");
}

double rel_diff(const Camera& a, const Camera& b) {
  double d = glm::length(a.eyep - b.eyep) / std::max(1.0, glm::length(a.eyep));
  for (int c = 0; c < 3; ++c) d = std::max(d, glm::length(a.P[c] - b.P[c]) / glm::length(a.P[c]));
  return d;
}

TEST(Synth, ReferenceViewsAreOneLookAtInThreeForms) {
  const int w = 640, h = 480, count = 7;
  for (const std::string& name : scene_names()) {
    SCOPED_TRACE(name);
    const SceneDef* def = find_scene(name);
    ASSERT_NE(def, nullptr);
    auto views = reference_views(name, count, w, h);
    auto looks = reference_look_ats(name, count);
    ASSERT_EQ(views.size(), std::size_t(count));
    ASSERT_EQ(looks.size(), std::size_t(count));
    for (int k = 0; k < count; ++k) {
      const View& v = views[k];
      EXPECT_EQ(v.name, "ref" + std::to_string(k));
      const char* form = k % 3 == 0 ? "look_at" : k % 3 == 1 ? "pinhole" : "eyep";
      EXPECT_TRUE(v.camera.contains(form)) << v.camera.dump();
      if (k % 3 == 1) {
        bool gl = name == "teapot" || name == "office";
        EXPECT_EQ(v.camera["pinhole"]["axes"], gl ? "opengl" : "opencv");
        EXPECT_EQ(v.camera["pinhole"]["cx"], w / 2.0);
        EXPECT_EQ(v.camera["pinhole"]["cy"], h / 2.0);
      }
      DepthKind want = name == "teapot"                 ? DepthKind::kRange
                       : name == "statue" && k % 2 == 1 ? DepthKind::kRange
                                                        : DepthKind::kZ;
      EXPECT_EQ(v.depth_kind, want) << k;
      auto cam = camera_from_json(v.camera, w, h, "x");
      ASSERT_TRUE(cam) << cam.error().message;
      auto intended = camera_from_look_at(looks[k], w, h);
      ASSERT_TRUE(intended);
      EXPECT_LT(rel_diff(*cam, *intended), 1e-9) << k;
      EXPECT_NEAR(looks[k].fov_deg, cam->fov_x_deg(), 1e-9);
      EXPECT_GE(looks[k].fov_deg, 50.0);
      EXPECT_LE(looks[k].fov_deg, 60.0);
      // The scene's center of interest is in front, at the image centre.
      EXPECT_EQ(looks[k].target, def->rig.target);
      Projected q = project(*cam, def->rig.target);
      EXPECT_TRUE(q.in_front);
      EXPECT_NEAR(q.x, w / 2.0, 1e-6);
      EXPECT_NEAR(q.y, h / 2.0, 1e-6);
      EXPECT_GT(q.z, 0.5);
    }
    // Distinct eyes, spread around the front (+z side of the target).
    for (int a = 0; a < count; ++a) {
      EXPECT_GT(looks[a].eye.z, def->rig.target.z);
      for (int b = a + 1; b < count; ++b) EXPECT_GT(glm::length(looks[a].eye - looks[b].eye), 0.1);
    }
  }
  EXPECT_TRUE(reference_views("kitchen", 3, w, h).empty());
  EXPECT_TRUE(reference_views("dining", 3, 0, h).empty());
}

// Nearest hit along a ray (Moller-Trumbore); returns the object id hit, 0 for none.
std::uint16_t first_hit(const Mesh& m, const glm::dvec3& o, const glm::dvec3& d,
                        double* distance = nullptr) {
  double best = 1e300;
  std::uint16_t id = 0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const glm::dvec3& a = m.positions[m.indices[t]];
    glm::dvec3 e1 = m.positions[m.indices[t + 1]] - a, e2 = m.positions[m.indices[t + 2]] - a;
    glm::dvec3 p = glm::cross(d, e2);
    double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-18) continue;
    glm::dvec3 s = o - a;
    double u = glm::dot(s, p) / det;
    if (u < 0 || u > 1) continue;
    glm::dvec3 q = glm::cross(s, e1);
    double v = glm::dot(d, q) / det;
    if (v < 0 || u + v > 1) continue;
    double dist = glm::dot(e2, q) / det;
    if (dist > 1e-9 && dist < best) {
      best = dist;
      id = m.objects[m.indices[t]];
    }
  }
  if (distance) *distance = best * glm::length(d);
  return id;
}

// The front layout as it was first written (its outputs are in the test fixtures and
// scenes users have written): the layouts must never change it.
std::vector<LookAt> original_front(const ViewRig& rig, int count) {
  const double pi = 3.14159265358979323846;
  const double step = (rig.span_deg / 2.0) / std::max(1, count / 2);
  std::vector<LookAt> views;
  for (int k = 0; k < count; ++k) {
    int i = (k + 1) / 2;
    double theta = (k % 2 == 1 ? i : -i) * step * pi / 180.0;
    glm::dvec3 eye =
        rig.target + glm::dvec3(rig.radius * std::sin(theta), 0.0, rig.radius * std::cos(theta));
    eye.y = rig.eye_height + 0.08 * std::sin(2.1 * k);
    views.push_back({eye, rig.target, {0.0, 1.0, 0.0}, rig.fov_deg});
  }
  return views;
}

TEST(Synth, FrontLayoutIsTheOriginalOne) {
  for (const std::string& name : scene_names()) {
    SCOPED_TRACE(name);
    const ViewRig& rig = find_scene(name)->rig;
    for (int count : {1, 2, 3, 5, 7, 64, 255, 256}) {
      auto looks = reference_look_ats(name, count);
      auto front = reference_look_ats(name, count, Layout::kFront);
      auto want = original_front(rig, count);
      ASSERT_EQ(looks.size(), want.size());
      ASSERT_EQ(front.size(), want.size());
      for (int k = 0; k < count; ++k) {
        for (const auto* got : {&looks[k], &front[k]}) {
          ASSERT_EQ(got->eye, want[k].eye) << count << " " << k;
          ASSERT_EQ(got->target, want[k].target);
          ASSERT_EQ(got->up, want[k].up);
          ASSERT_EQ(got->fov_deg, want[k].fov_deg);
        }
      }
    }
  }
  // Values the first build wrote into dining/scene.json (--views 3).
  auto d = reference_look_ats("dining", 3);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].eye, glm::dvec3(0.0, 1.75, 1.8499999999999999));
  EXPECT_NEAR(d[1].eye.x, 2.4 * std::sin(25.0 * 3.14159265358979323846 / 180.0), 1e-15);
  EXPECT_NEAR(d[1].eye.y, 1.75 + 0.08 * std::sin(2.1), 1e-15);
  EXPECT_NEAR(d[2].eye.x, -d[1].eye.x, 1e-15);
}

TEST(Synth, LayoutNames) {
  EXPECT_EQ(layout_names(), (std::vector<std::string>{"front", "arc", "walk"}));
  for (std::size_t i = 0; i < layout_names().size(); ++i) {
    auto l = parse_layout(layout_names()[i]);
    ASSERT_TRUE(l);
    EXPECT_EQ(static_cast<std::size_t>(*l), i);
  }
  auto bad = parse_layout("spiral");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "unknown layout \"spiral\" (layouts: front, arc, walk)");
}

// Whether an object is a plane (floor, wall, ground, ceiling): thin along one axis.
bool planar(const Box3& b) {
  glm::dvec3 s = b.size();
  return std::min({s.x, s.y, s.z}) < 1e-6;
}

// Every view of the capture layouts: a valid camera that sees the scene's center of interest
// (in front, well inside the image, nothing near the eye in the way), its eye inside the
// room or over the ground and outside every object, distinct, and deterministic.
TEST(Synth, CaptureLayoutsGiveValidCameras) {
  const int w = 640, h = 480, count = 256;
  for (const std::string& name : scene_names()) {
    Scene s = scene_or_die(name);
    const SceneDef* def = find_scene(name);
    Box3 room;  // the extent of the planes: the eyes stay within it (in x and z)
    std::vector<std::pair<std::string, Box3>> solids;
    for (const Object& o : s.objects) {
      Box3 b = bounds_of(s, {o.id});
      if (planar(b)) {
        room.lo = glm::min(room.lo, b.lo);
        room.hi = glm::max(room.hi, b.hi);
      } else {
        solids.push_back({o.name, b});
      }
    }
    for (Layout layout : {Layout::kArc, Layout::kWalk}) {
      SCOPED_TRACE(name + " " + layout_names()[static_cast<int>(layout)]);
      auto looks = reference_look_ats(name, count, layout);
      ASSERT_EQ(looks.size(), std::size_t(count));
      auto again = reference_look_ats(name, count, layout);
      auto views = reference_views(name, count, w, h, layout);
      ASSERT_EQ(views.size(), std::size_t(count));
      double min_gap = 1e300, max_gap = 0, path = 0;
      for (int k = 0; k < count; ++k) {
        const LookAt& la = looks[k];
        ASSERT_EQ(la.eye, again[k].eye) << k;
        ASSERT_EQ(la.target, again[k].target) << k;
        ASSERT_EQ(la.up, again[k].up) << k;
        auto cam = camera_from_look_at(la, w, h);
        ASSERT_TRUE(cam) << k;
        auto stored = camera_from_json(views[k].camera, w, h, "x");
        ASSERT_TRUE(stored) << k;
        EXPECT_LT(rel_diff(*stored, *cam), 1e-9) << k;
        EXPECT_EQ(views[k].name, "ref" + std::to_string(k));
        EXPECT_EQ(views[k].depth_kind, reference_views(name, count, w, h)[k].depth_kind);
        // Forms cycle as in the front layout.
        const char* form = k % 3 == 0 ? "look_at" : k % 3 == 1 ? "pinhole" : "eyep";
        EXPECT_TRUE(views[k].camera.contains(form)) << k;
        // Upright, within a few degrees.
        EXPECT_GT(glm::dot(glm::normalize(la.up), glm::dvec3(0, 1, 0)), std::cos(0.06)) << k;
        Projected q = project(*cam, def->rig.target);
        ASSERT_TRUE(q.in_front) << k;
        EXPECT_GT(q.x, 0.15 * w) << k;
        EXPECT_LT(q.x, 0.85 * w) << k;
        EXPECT_GT(q.y, 0.15 * h) << k;
        EXPECT_LT(q.y, 0.85 * h) << k;
        const glm::dvec3& e = la.eye;
        EXPECT_GT(e.x, room.lo.x + 0.2) << k;
        EXPECT_LT(e.x, room.hi.x - 0.2) << k;
        EXPECT_GT(e.z, room.lo.z + 0.2) << k;
        EXPECT_LT(e.z, room.hi.z - 0.2) << k;
        EXPECT_GT(e.y, 1.0) << k;
        if (room.hi.y > 0) {
          EXPECT_LT(e.y, room.hi.y - 0.3) << k;
        }
        for (const auto& [obj, b] : solids) {
          glm::dvec3 c = glm::clamp(e, b.lo, b.hi);
          EXPECT_GT(glm::length(e - c), 0.3) << k << " near " << obj;
        }
        for (int j = 0; j < k; ++j) ASSERT_GT(glm::length(looks[j].eye - e), 1e-3) << j << " " << k;
        if (k > 0) {
          double gap = glm::length(e - looks[k - 1].eye);
          min_gap = std::min(min_gap, gap);
          max_gap = std::max(max_gap, gap);
          path += gap;
        }
      }
      // Capture order: consecutive views close together, along a path of some length.
      EXPECT_GT(path, 3.0);
      EXPECT_LT(max_gap, 2.5 * path / (count - 1) + 0.03);
      EXPECT_LT(max_gap, 0.1);
      std::printf("[ layout   ] %-7s %-5s path %.2f m, consecutive eyes %.3f..%.3f m apart\n",
                  name.c_str(), layout_names()[static_cast<int>(layout)].c_str(), path, min_gap,
                  max_gap);
      // Nothing close to the eye hides the center of interest (every 8th view: ray casts).
      for (int k = 0; k < count; k += 8) {
        const LookAt& la = looks[k];
        double dist = 0;
        first_hit(s.mesh, la.eye, def->rig.target - la.eye, &dist);
        EXPECT_GT(dist, 0.6 * glm::length(def->rig.target - la.eye)) << k;
      }
    }
  }
}

TEST(Synth, CaptureLayoutsOfFewViews) {
  for (const std::string& name : scene_names()) {
    for (Layout layout : {Layout::kArc, Layout::kWalk}) {
      auto one = reference_look_ats(name, 1, layout);
      ASSERT_EQ(one.size(), 1u);
      auto two = reference_look_ats(name, 2, layout);
      ASSERT_EQ(two.size(), 2u);
      // The path's ends: two views far apart, one view in the middle.
      EXPECT_GT(glm::length(two[0].eye - two[1].eye), 2.0) << name;
      auto three = reference_look_ats(name, 3, layout);
      EXPECT_LT(glm::length(one[0].eye - three[1].eye), 0.03) << name;
      EXPECT_TRUE(reference_look_ats(name, 0, layout).empty());
    }
  }
  EXPECT_TRUE(reference_look_ats("kitchen", 3, Layout::kArc).empty());
}

TEST(Synth, DiningPlate0IsTheVisibleLowerRightPlateOfView0) {
  Scene s = scene_or_die("dining");
  const int w = 640, h = 480;
  auto views = reference_views("dining", 4, w, h);
  auto cam = camera_from_json(views.at(0).camera, w, h, "x");
  ASSERT_TRUE(cam);
  Box3 b = bounds_of(s, {id_of(s, "plate0")});
  glm::dvec3 center(0.5 * (b.lo.x + b.hi.x), b.hi.y - 0.01, 0.5 * (b.lo.z + b.hi.z));
  EXPECT_NEAR(b.lo.y, 0.751, 1e-9);  // on the table
  Projected q = project(*cam, center);
  ASSERT_TRUE(q.in_front);
  EXPECT_GT(q.x, 0.6 * w);
  EXPECT_LT(q.x, w);
  EXPECT_GT(q.y, 0.6 * h);
  EXPECT_LT(q.y, h);
  for (const char* other : {"plate1", "plate2"}) {
    Box3 ob = bounds_of(s, {id_of(s, other)});
    Projected p = project(*cam, 0.5 * (ob.lo + ob.hi));
    EXPECT_TRUE(p.x < q.x || p.y < q.y) << other;
  }
  // Nothing hides its centre from the eye.
  EXPECT_EQ(first_hit(s.mesh, cam->eyep, center - cam->eyep), id_of(s, "plate0"));
  std::printf("[ dining   ] plate0 at (%.0f, %.0f) in ref0 (%dx%d)\n", q.x, q.y, w, h);
}

// --depth-noise specs: the named profiles, a,b,c, and refusals that name the value.
TEST(DepthNoise, SpecsParseOrAreRefused) {
  EXPECT_TRUE(parse_depth_noise("none")->none());
  const DepthNoise mvs = *parse_depth_noise("mvs");
  EXPECT_EQ(mvs.model, (DepthUncertainty{0, 0.0025, 0, 0}));
  const DepthNoise kinect = *parse_depth_noise("kinect");
  EXPECT_EQ(kinect.model, (DepthUncertainty{0, 0, 1.5e-3, 1e-3}));
  const DepthNoise abc = *parse_depth_noise("0.001,0.002,0.0005");
  EXPECT_EQ(abc.model, (DepthUncertainty{0.001, 0.002, 0.0005, 0}));
  EXPECT_GT(abc.flying, 0.0);
  for (const char* bad : {"", "kinetic", "1,2", "1,2,3,4", "1,-2,3", "1,,3", "nan,0,0", "1,2,x"}) {
    auto r = parse_depth_noise(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().message, "'" + std::string(bad) +
                                     "' is not a depth noise (none, mvs, kinect, or a,b,c: three "
                                     "numbers >= 0)");
  }
}

// A z-depth map: a wall at z = 4 with a box at z = 2 in its middle, 0 (no data) in a corner.
Image two_planes(int w, int h) {
  Image d(w, h, 1);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const bool box = i >= w / 4 && i < 3 * w / 4 && j >= h / 4 && j < 3 * h / 4;
      d.pixels[std::size_t(j) * w + i] = i < 8 && j < 8 ? 0.f : box ? 2.f : 4.f;
    }
  }
  return d;
}

// The noise: away from edges, Gaussian along the ray with the model's sigma (within 5%, mean
// within 3 standard errors); holes and flying pixels at the box's edges in about the fractions
// asked, flying values between the two sides; dropout elsewhere; no-data pixels stay so; the
// same seed gives the same bytes, another seed others.
TEST(DepthNoise, MatchesItsModelAtEdgesAndAway) {
  const int w = 256, h = 192;
  const Camera cam = *camera_from_look_at({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 60.0}, w, h);
  const Image exact = two_planes(w, h);
  DepthNoise n = *parse_depth_noise("0.001,0.004,0");
  const Image a = noisy_depth(exact, cam, DepthKind::kZ, n, 0);
  EXPECT_EQ(a.pixels, noisy_depth(exact, cam, DepthKind::kZ, n, 0).pixels);
  EXPECT_NE(a.pixels, noisy_depth(exact, cam, DepthKind::kZ, n, 1).pixels);
  DepthNoise other = n;
  other.seed = 2;
  EXPECT_NE(a.pixels, noisy_depth(exact, cam, DepthKind::kZ, other, 0).pixels);
  auto edge = [&](int i, int j) {  // a box edge pixel (either side)
    const bool x_edge = (i == w / 4 - 1 || i == w / 4 || i == 3 * w / 4 - 1 || i == 3 * w / 4) &&
                        j >= h / 4 && j < 3 * h / 4;
    const bool y_edge = (j == h / 4 - 1 || j == h / 4 || j == 3 * h / 4 - 1 || j == 3 * h / 4) &&
                        i >= w / 4 && i < 3 * w / 4;
    return x_edge || y_edge;
  };
  std::map<float, std::vector<double>> residual;  // per exact depth, away from edges
  std::size_t edges = 0, edge_holes = 0, flying = 0, inner = 0, dropped = 0;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const std::size_t p = std::size_t(j) * w + i;
      const float e = exact.pixels[p], v = a.pixels[p];
      if (e == 0) {
        EXPECT_EQ(v, 0.f);
        continue;
      }
      if (edge(i, j)) {
        ++edges;
        edge_holes += v == 0;
        // 6 sigma of the farther side around the mix: a flying pixel is off both sides.
        const bool off = std::abs(v - 2.f) > 6 * 0.009f && std::abs(v - 4.f) > 6 * 0.017f;
        flying += v != 0 && off;
        if (v != 0) {
          EXPECT_TRUE(v > 2.f - 0.06f && v < 4.f + 0.11f) << i << " " << j << " " << v;
        }
      } else if (i > 8 || j > 8) {
        ++inner;
        if (v == 0) {
          ++dropped;
        } else {
          residual[e].push_back(double(v) - e);
        }
      }
    }
  }
  for (const auto& [z, r] : residual) {
    double mean = 0, var = 0;
    for (double x : r) mean += x;
    mean /= double(r.size());
    for (double x : r) var += (x - mean) * (x - mean);
    const double sigma = std::sqrt(var / double(r.size() - 1)), want = n.model.sigma(z);
    EXPECT_NEAR(sigma, want, 0.05 * want) << z;
    EXPECT_LT(std::abs(mean), 3 * want / std::sqrt(double(r.size()))) << z;
  }
  EXPECT_NEAR(double(edge_holes) / double(edges), n.edge_holes, 0.06);
  EXPECT_NEAR(double(flying) / double(edges), n.flying, 0.08);
  EXPECT_NEAR(double(dropped) / double(inner), n.dropout, 0.002);
}

// Quantization: kinect's 1 mm steps hold every value a multiple of 1 mm; range depth gets the
// noise of its z (sigma grows along the ray alike).
TEST(DepthNoise, StepsAndRangeDepth) {
  const int w = 64, h = 48;
  const Camera cam = *camera_from_look_at({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 60.0}, w, h);
  Image range(w, h, 1, 3.f);
  DepthNoise k = *parse_depth_noise("kinect");
  k.edge_holes = k.flying = k.dropout = 0;
  const Image q = noisy_depth(range, cam, DepthKind::kRange, k, 0);
  double var = 0;
  for (float v : q.pixels) {
    ASSERT_GT(v, 0.f);
    EXPECT_NEAR(v / 1e-3, std::round(v / 1e-3), 1e-3) << v;
    var += (v - 3.0) * (v - 3.0);
  }
  // z < 3 off the axis, so sigma(z) there is below sigma(3): the spread lies under it.
  const double sigma = std::sqrt(var / double(q.pixels.size()));
  EXPECT_GT(sigma, 0.7 * k.model.sigma(3.0));
  EXPECT_LT(sigma, 1.05 * k.model.sigma(3.0));
}

}  // namespace
}  // namespace ibr::synth
