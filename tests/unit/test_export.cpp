// Exporting an edited scene (edit/export.hpp) on a small ibr-synth dining room (3 views of
// 96 x 72): the nerfstudio folder reads back through ibr-scene's importer with the same
// cameras, and the re-imported scene, each reference drawn alone from its own camera, gives
// the exported frames back byte for byte; a cut is gone from the frames, which are the cut
// state's renders; a depth beyond 16-bit millimetres is refused; the PLY holds one vertex per
// drawn pixel at its world position, the same bytes every time; the COLMAP model has the
// references' cameras and consistent tracks and reads back; a flattened scene renders as the
// state does.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <sstream>

#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/cut.hpp"
#include "edit/export.hpp"
#include "pipeline/scene_render.hpp"
#include "raster/selection.hpp"
#include "scene/importers.hpp"
#include "support/scratch.hpp"
#include "support/test_context.hpp"
#include "synth/write.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

std::uint8_t byte_of(float linear) {
  return std::uint8_t(std::lround(linear_to_srgb(std::clamp(linear, 0.f, 1.f)) * 255.f));
}

class ExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testdata::scratch("export"));
    ASSERT_TRUE(synth::write_scene("dining", *dir_ / "src", 3, 96, 72));
    scene_ = new Scene(*load_scene(*dir_ / "src" / "scene.json"));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete dir_;
  }
  static std::span<const Scene> scenes() { return {scene_, 1}; }
  static inline fs::path* dir_ = nullptr;
  static inline Scene* scene_ = nullptr;
};

TEST_F(ExportTest, PinholeOfInvertsCameraFromPinhole) {
  for (const ComponentInfo& c : scene_->components) {
    for (CameraAxes axes : {CameraAxes::kOpenCV, CameraAxes::kOpenGL}) {
      auto ph = pinhole_of(c.camera, axes);
      ASSERT_TRUE(ph) << ph.error().message;
      auto back = camera_from_pinhole(*ph, c.camera.width, c.camera.height);
      ASSERT_TRUE(back);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(back->eyep[k], c.camera.eyep[k], 1e-12);
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(back->P[k][r], c.camera.P[k][r], 1e-12);
      }
    }
  }
  Camera skewed = scene_->components[0].camera;
  skewed.P[1] += 0.1 * skewed.P[0];
  EXPECT_FALSE(pinhole_of(skewed, CameraAxes::kOpenGL));
}

// What a capture's file gives, a float32-precision rotation (orthonormal to ~1e-7 only) and
// fx = 800/3, comes back from pinhole_of exactly as read, in either axes; a camera moved
// since gets its own pinhole instead.
TEST(PinholeOf, GivesBackThePinholeAsRead) {
  Pinhole read;
  read.fx = 800.0 / 3.0, read.fy = 266.6666666666667, read.cx = 80.0, read.cy = 59.5;
  const double a = 0.7, b = 0.3;
  const glm::dmat3 R = glm::dmat3(glm::rotate(glm::dmat4(1.0), a, glm::dvec3(0, 1, 0)) *
                                  glm::rotate(glm::dmat4(1.0), b, glm::dvec3(1, 0, 0)));
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) read.world_from_camera[c][r] = double(float(R[c][r]));
  }
  read.world_from_camera[3] = glm::dvec4(0.1, 1.7, 2.3, 1.0);
  for (CameraAxes from : {CameraAxes::kOpenGL, CameraAxes::kOpenCV}) {
    read.axes = from;
    auto cam = camera_from_pinhole(read, 160, 120);
    ASSERT_TRUE(cam) << cam.error().message;
    // Without the record, the float32 rotation's norms change fx in the 8th digit.
    Camera plain = *cam;
    plain.read_as.reset();
    EXPECT_NE(pinhole_of(plain, from)->fx, read.fx);
    for (CameraAxes to : {CameraAxes::kOpenGL, CameraAxes::kOpenCV}) {
      auto ph = pinhole_of(*cam, to);
      ASSERT_TRUE(ph);
      EXPECT_EQ(ph->fx, read.fx);
      EXPECT_EQ(ph->fy, read.fy);
      EXPECT_EQ(ph->cx, read.cx);
      EXPECT_EQ(ph->cy, read.cy);
      const double flip = to == from ? 1.0 : -1.0;
      for (int r = 0; r < 3; ++r) {
        EXPECT_EQ(ph->world_from_camera[0][r], read.world_from_camera[0][r]);
        EXPECT_EQ(ph->world_from_camera[1][r], flip * read.world_from_camera[1][r]);
        EXPECT_EQ(ph->world_from_camera[2][r], flip * read.world_from_camera[2][r]);
        EXPECT_EQ(ph->world_from_camera[3][r], read.world_from_camera[3][r]);
      }
    }
    Camera moved = *cam;
    moved.eyep.x += 1.0;
    EXPECT_NEAR(pinhole_of(moved, from)->world_from_camera[3][0], 1.1, 1e-12);
  }
}

TEST_F(ExportTest, NerfstudioReadsBackAndReproducesTheFrames) {
  const fs::path out = *dir_ / "ns";
  State state = initial_state(*scene_);
  NerfstudioOptions opt;
  std::vector<std::string> progress;
  opt.progress = [&](std::size_t, std::size_t, const std::string& n) { progress.push_back(n); };
  auto st = export_nerfstudio(testdata::context(), scenes(), state, out, opt);
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(st->frames, 3u);
  EXPECT_EQ(progress, (std::vector<std::string>{"ref0", "ref1", "ref2"}));
  auto manifest = manifest_from_transforms(out / "transforms.json", out / "scene.json");
  ASSERT_TRUE(manifest) << manifest.error().message;
  ASSERT_TRUE(write_manifest(out / "scene.json", *manifest));
  auto again = load_scene(out / "scene.json");
  ASSERT_TRUE(again) << again.error().message;
  ASSERT_EQ(again->components.size(), 3u);
  const State again_state = initial_state(*again);
  RenderSettings point;
  point.mode = RenderMode::kPoint;
  for (std::size_t k = 0; k < 3; ++k) {
    const Camera& a = scene_->components[k].camera;
    const Camera& b = again->components[k].camera;
    EXPECT_EQ(again->components[k].name, scene_->components[k].name);
    ASSERT_EQ(b.width, a.width);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(b.eyep[c], a.eyep[c], 1e-9);
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(b.P[c][r], a.P[c][r], 1e-9);
    }
    const std::string name = scene_->components[k].name;
    const Image frame = *read_color_image(out / "images" / (name + ".png"));
    const Image mask = *read_image_raw(out / "masks" / (name + ".png"));
    // The frame is the state's render (all references, the state's triangle mode).
    RenderSettings tri;
    auto shown =
        render_scene(testdata::context(), *scene_, state, a, tri, {}, *parse_references("all"));
    ASSERT_TRUE(shown);
    ReferenceChoice alone;
    alone.kind = ReferenceChoice::Kind::kNames;
    alone.names = {name};
    auto r = render_scene(testdata::context(), *again, again_state, b, point, {}, alone);
    ASSERT_TRUE(r) << r.error().message;
    std::size_t covered = 0, differ = 0, frame_differ = 0;
    for (std::size_t p = 0; p < std::size_t(a.width) * a.height; ++p) {
      const bool on = shown->result.color.pixels[4 * p + 3] > 0;
      EXPECT_EQ(mask.pixels[p], on ? 255.f : 0.f);
      EXPECT_EQ(r->result.color.pixels[4 * p + 3] > 0, on) << p;
      covered += on;
      for (int c = 0; c < 3; ++c) {
        frame_differ += byte_of(frame.pixels[3 * p + c]) !=
                        byte_of(shown->result.color.pixels[4 * p + c]);
        if (on) differ += byte_of(frame.pixels[3 * p + c]) != byte_of(r->result.color.pixels[4 * p + c]);
      }
    }
    EXPECT_GT(covered, std::size_t(a.width) * a.height / 2);
    EXPECT_EQ(differ, 0u) << name;
    EXPECT_EQ(frame_differ, 0u) << name;
  }
  // Replacing needs force.
  EXPECT_FALSE(export_nerfstudio(testdata::context(), scenes(), state, out, {}));
  NerfstudioOptions force;
  force.force = true;
  EXPECT_TRUE(export_nerfstudio(testdata::context(), scenes(), state, out, force));
}

TEST_F(ExportTest, ACutIsGoneFromTheFrames) {
  State state = initial_state(*scene_);
  Selection sel{96, 72, std::vector<std::uint8_t>(96 * 72)};
  add_box(sel, {30, 25, 66, 50});
  auto hits =
      classify_view(testdata::context(), *scene_, state, state.views[0], sel, kDefaultTolerance);
  ASSERT_TRUE(hits);
  State cut = state;
  apply_cut(cut, *hits, {});
  ASSERT_TRUE(export_nerfstudio(testdata::context(), scenes(), state, *dir_ / "before", {}));
  ASSERT_TRUE(export_nerfstudio(testdata::context(), scenes(), cut, *dir_ / "after", {}));
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string name = scene_->components[k].name;
    const Image before = *read_image_raw(*dir_ / "before" / "images" / (name + ".png"));
    const Image after = *read_image_raw(*dir_ / "after" / "images" / (name + ".png"));
    const Image after_depth = *read_image_raw(*dir_ / "after" / "depth" / (name + ".png"));
    RenderSettings with_z;
    with_z.aovs.z = true;
    auto shown = render_scene(testdata::context(), *scene_, cut, scene_->components[k].camera,
                              with_z, {}, *parse_references("all"));
    ASSERT_TRUE(shown);
    std::size_t changed = 0, unlike = 0;
    for (std::size_t p = 0; p < after.pixels.size() / 3; ++p) {
      bool diff = false;
      for (int c = 0; c < 3; ++c) {
        diff = diff || before.pixels[3 * p + c] != after.pixels[3 * p + c];
        unlike += after.pixels[3 * p + c] != byte_of(shown->result.color.pixels[4 * p + c]);
      }
      changed += diff;
      const float z = shown->result.color.pixels[4 * p + 3] > 0 ? shown->result.z.pixels[p] : 0.f;
      EXPECT_EQ(after_depth.pixels[p], float(std::round(double(z) * 1000.0))) << p;
    }
    EXPECT_GT(changed, 200u) << name;  // the box's content is gone
    EXPECT_EQ(unlike, 0u) << name;     // and the frame is the cut state's render
  }
}

TEST_F(ExportTest, DepthBeyondMillimetresIsRefused) {
  State state = initial_state(*scene_);
  // The room scaled 100 times about the first camera's eye: depths of hundreds of units.
  const glm::dvec3 e = scene_->components[0].camera.eyep;
  state.layers[0].sublayers[0].world_from_object =
      glm::translate(glm::dmat4(1.0), e) * glm::scale(glm::dmat4(1.0), glm::dvec3(100.0)) *
      glm::translate(glm::dmat4(1.0), -e);
  auto r = export_nerfstudio(testdata::context(), scenes(), state, *dir_ / "far", {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("frame ref0: depth "), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("--depth exr"), std::string::npos);
  EXPECT_FALSE(fs::exists(*dir_ / "far"));
  NerfstudioOptions exr;
  exr.depth_exr = true;
  ASSERT_TRUE(export_nerfstudio(testdata::context(), scenes(), state, *dir_ / "far", exr));
  const Image d = *read_image_raw(*dir_ / "far" / "depth" / "ref0.exr");
  float zmax = 0;
  for (float v : d.pixels) zmax = std::max(zmax, v);
  EXPECT_GT(zmax, 65.535f);
}

// On 8 views of an arc, each frame is drawn by the references auto chooses for it, as
// render_scene draws that camera; --cameras views renders the state's views.
TEST_F(ExportTest, FramesDrawTheReferencesRenderSceneChooses) {
  const fs::path src = *dir_ / "arc8";
  ASSERT_TRUE(synth::write_scene("dining", src, 8, 96, 72, synth::Layout::kArc));
  const Scene arc = *load_scene(src / "scene.json");
  State state = initial_state(arc);
  state.render.mode = RenderMode::kPoint;
  state.views.push_back({"side", arc.components[5].camera});
  NerfstudioOptions views;
  views.cameras = NerfstudioOptions::Cameras::kViews;
  for (const NerfstudioOptions& opt : {NerfstudioOptions{}, views}) {
    const fs::path out = *dir_ / (opt.cameras == views.cameras ? "arc8-views" : "arc8-refs");
    auto st = export_nerfstudio(testdata::context(), {&arc, 1}, state, out, opt);
    ASSERT_TRUE(st) << st.error().message;
    std::vector<std::pair<std::string, Camera>> frames;
    if (opt.cameras == views.cameras) {
      for (const DisplayView& v : state.views) frames.push_back({v.name, v.camera});
    } else {
      for (const ComponentInfo& c : arc.components) frames.push_back({c.name, c.camera});
    }
    ASSERT_EQ(st->frames, frames.size());
    RenderSettings rs;
    rs.mode = RenderMode::kPoint;
    for (const auto& [name, cam] : frames) {
      const Image frame = *read_image_raw(out / "images" / (name + ".png"));
      auto shown = render_scene(testdata::context(), arc, state, cam, rs, {});
      ASSERT_TRUE(shown);
      EXPECT_LT(shown->stats.selection.selected, 8u) << name;
      std::size_t unlike = 0;
      for (std::size_t p = 0; p < frame.pixels.size() / 3; ++p) {
        for (int c = 0; c < 3; ++c)
          unlike += frame.pixels[3 * p + c] != byte_of(shown->result.color.pixels[4 * p + c]);
      }
      EXPECT_EQ(unlike, 0u) << name;
    }
  }
}

struct Ply {
  std::size_t count = 0;
  std::vector<float> xyz;
  std::vector<std::uint8_t> rgb;
};
Ply read_ply(const std::string& bytes, bool normals) {
  Ply p;
  const std::size_t end = bytes.find("end_header\n");
  EXPECT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end);
  EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  const std::size_t v = header.find("element vertex ");
  p.count = std::stoull(header.substr(v + 15));
  const std::size_t stride = normals ? 27 : 15;
  const char* b = bytes.data() + end + 11;
  EXPECT_EQ(bytes.size() - (end + 11), p.count * stride);
  for (std::size_t k = 0; k < p.count; ++k) {
    float f[3];
    std::memcpy(f, b + k * stride, 12);
    p.xyz.insert(p.xyz.end(), f, f + 3);
    for (int c = 0; c < 3; ++c) p.rgb.push_back(std::uint8_t(b[k * stride + 12 + c]));
  }
  return p;
}

TEST_F(ExportTest, PlyHoldsEveryDrawnPixelAtItsWorldPosition) {
  State state = initial_state(*scene_);
  const fs::path a = *dir_ / "a.ply", b = *dir_ / "b.ply";
  auto st = export_ply(testdata::context(), scenes(), state, a, {});
  ASSERT_TRUE(st) << st.error().message;
  ASSERT_TRUE(export_ply(testdata::context(), scenes(), state, b, {}));
  const std::string bytes = *read_text_file(a, 1 << 30);
  EXPECT_EQ(bytes, *read_text_file(b, 1 << 30));
  const Ply ply = read_ply(bytes, false);
  auto list = load_draw_list(testdata::pool(), *scene_, state);
  ASSERT_TRUE(list);
  EXPECT_EQ(ply.count, list->pixels_warped);
  EXPECT_EQ(st->points, list->pixels_warped);
  // The bounding box of the points eyep + z * ray(pixel center), from the components.
  glm::dvec3 lo(1e30), hi(-1e30), plo(1e30), phi(-1e30);
  for (const ComponentInfo& c : scene_->components) {
    const ComponentData d = *load_component(c);
    for (int j = 0; j < c.camera.height; ++j) {
      for (int i = 0; i < c.camera.width; ++i) {
        const float disp = d.disparity.pixels[std::size_t(j) * c.camera.width + i];
        if (!(disp > 0)) continue;
        const glm::dvec3 x = c.camera.eyep + c.camera.ray(i + 0.5, j + 0.5) / double(disp);
        lo = glm::min(lo, x), hi = glm::max(hi, x);
      }
    }
  }
  for (std::size_t k = 0; k < ply.count; ++k) {
    const glm::dvec3 x(ply.xyz[3 * k], ply.xyz[3 * k + 1], ply.xyz[3 * k + 2]);
    plo = glm::min(plo, x), phi = glm::max(phi, x);
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(plo[c], lo[c], 1e-4 * (1 + std::abs(lo[c])));
    EXPECT_NEAR(phi[c], hi[c], 1e-4 * (1 + std::abs(hi[c])));
  }
  // Normals, and the voxel merge.
  PlyOptions n;
  n.normals = true;
  ASSERT_TRUE(export_ply(testdata::context(), scenes(), state, *dir_ / "n.ply", n));
  EXPECT_EQ(read_ply(*read_text_file(*dir_ / "n.ply", 1 << 30), true).count, ply.count);
  PlyOptions v;
  v.voxel = 0.25;
  auto vs = export_ply(testdata::context(), scenes(), state, *dir_ / "v.ply", v);
  ASSERT_TRUE(vs);
  EXPECT_GT(vs->points, 0u);
  EXPECT_LT(vs->points, ply.count / 4);
  // A cut takes the points with it (the clipboard is not drawn); an unknown layer is refused.
  Selection sel{96, 72, std::vector<std::uint8_t>(96 * 72)};
  add_box(sel, {30, 25, 66, 50});
  State cut = state;
  apply_cut(
      cut,
      *classify_view(testdata::context(), *scene_, state, state.views[0], sel, kDefaultTolerance),
      {});
  auto cs = export_ply(testdata::context(), scenes(), cut, *dir_ / "cut.ply", {});
  ASSERT_TRUE(cs);
  EXPECT_LT(cs->points, ply.count);
  PlyOptions bad;
  bad.layers = {"nope"};
  auto e = export_ply(testdata::context(), scenes(), state, *dir_ / "bad.ply", bad);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().message, "no layer \"nope\" (layers: 0 layer0)");
  EXPECT_FALSE(fs::exists(*dir_ / "bad.ply"));
}

// PSNR of the RGB of two RGBA renders, linear in [0, 1] (holes black in both).
double psnr(const Image& a, const Image& b) {
  double sum = 0;
  const std::size_t n = std::size_t(a.width) * a.height;
  for (std::size_t p = 0; p < n; ++p) {
    for (int c = 0; c < 3; ++c) {
      const double d = double(a.pixels[4 * p + c]) - b.pixels[4 * p + c];
      sum += d * d;
    }
  }
  return sum == 0 ? HUGE_VAL : 10.0 * std::log10(double(3 * n) / sum);
}

// The COLMAP model: its poses are the references' cameras; every track entry is a 2D point of
// that image at the point's projection, naming the point back; the model re-imported with
// its depth maps draws each frame again from its own camera.
TEST_F(ExportTest, ColmapModelHasTheCamerasAndConsistentTracks) {
  const fs::path out = *dir_ / "colmap";
  State state = initial_state(*scene_);
  state.render.mode = RenderMode::kPoint;
  auto st = export_colmap(testdata::context(), scenes(), state, out, {});
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(st->frames, 3u);
  const fs::path sparse = out / "sparse" / "0";
  auto cams = parse_colmap_cameras(*read_text_file(sparse / "cameras.txt", 1 << 20), "cameras");
  ASSERT_TRUE(cams) << cams.error().message;
  EXPECT_EQ(cams->size(), 1u);  // three references of one size and intrinsics
  const std::string images_text = *read_text_file(sparse / "images.txt", 1 << 26);
  auto images = parse_colmap_images(images_text, "images");
  ASSERT_TRUE(images) << images.error().message;
  ASSERT_EQ(images->size(), 3u);
  std::vector<Camera> cameras;
  for (std::size_t k = 0; k < 3; ++k) {
    const ColmapImage& im = (*images)[k];
    EXPECT_EQ(im.name, scene_->components[k].name + ".png");
    const ColmapCamera& c = cams->at(im.camera_id);
    Pinhole ph{c.fx, c.fy, c.cx, c.cy, im.world_from_camera, CameraAxes::kOpenCV};
    auto cam = camera_from_pinhole(ph, c.width, c.height);
    ASSERT_TRUE(cam);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(cam->eyep[a], scene_->components[k].camera.eyep[a], 1e-9);
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(cam->P[a][r], scene_->components[k].camera.P[a][r], 1e-9);
    }
    cameras.push_back(*cam);
  }
  // The 2D points of each image: the line after its image line.
  std::vector<std::vector<std::array<double, 3>>> points2d;
  {
    std::istringstream in(images_text);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) {
      if (l.empty() || l[0] != '#') lines.push_back(l);
    }
    ASSERT_EQ(lines.size(), 6u);
    for (int k = 0; k < 3; ++k) {
      std::istringstream p(lines[2 * k + 1]);
      points2d.emplace_back();
      for (double x, y, id; p >> x >> y >> id;) points2d.back().push_back({x, y, id});
    }
  }
  std::istringstream pts(*read_text_file(sparse / "points3D.txt", 1 << 26));
  std::size_t count = 0, multi = 0;
  for (std::string line; std::getline(pts, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream p(line);
    double id, x, y, z, r, g, b, err;
    ASSERT_TRUE(p >> id >> x >> y >> z >> r >> g >> b >> err);
    std::size_t observations = 0;
    for (double img, idx; p >> img >> idx; ++observations) {
      ASSERT_GE(img, 1);
      ASSERT_LE(img, 3);
      const auto& list = points2d[std::size_t(img) - 1];
      ASSERT_LT(idx, list.size());
      const auto& pt = list[std::size_t(idx)];
      EXPECT_EQ(pt[2], id);
      const Projected q = project(cameras[std::size_t(img) - 1], {x, y, z});
      ASSERT_TRUE(q.in_front);
      EXPECT_NEAR(q.x, pt[0], 1e-3);
      EXPECT_NEAR(q.y, pt[1], 1e-3);
    }
    EXPECT_GE(observations, 1u);
    multi += observations > 1;
    ++count;
  }
  EXPECT_EQ(count, st->points);
  EXPECT_GT(multi, count / 2);  // the references overlap: most points are seen twice or more
  // Re-imported, each reference alone from its own camera draws its frame again.
  ColmapImport in;
  in.sparse_dir = sparse;
  in.depth_dir = out / "stereo" / "depth_maps";
  auto manifest = manifest_from_colmap(in, out / "scene.json");
  ASSERT_TRUE(manifest) << manifest.error().message;
  ASSERT_TRUE(write_manifest(out / "scene.json", *manifest));
  const Scene again = *load_scene(out / "scene.json");
  RenderSettings point;
  point.mode = RenderMode::kPoint;
  for (std::size_t k = 0; k < 3; ++k) {
    auto shown = render_scene(testdata::context(), *scene_, state, cameras[k], point, {},
                              *parse_references("all"));
    auto r =
        render_scene(testdata::context(), again, initial_state(again), again.components[k].camera,
                     point, {}, *parse_references(again.components[k].name));
    ASSERT_TRUE(shown && r);
    EXPECT_GE(psnr(r->result.color, shown->result.color), 40.0) << k;
  }
}

// A flattened scene renders as the state does: a cut, and a layer placed rigidly (turned and
// moved: the same renders in point and triangle mode), by a similarity (also scaled) or by a
// transform that is none (stretched). Scaled placements are compared in point mode only: on
// this synthetic room the references see the wall at exactly equal depths, and triangle
// mode's z-buffer ties then flip with last-bit changes of the placed camera (36-40 dB
// measured). A state that draws nothing is refused with nothing written.
TEST_F(ExportTest, FlattenedSceneRendersAsTheState) {
  State cut = initial_state(*scene_);
  Selection sel{96, 72, std::vector<std::uint8_t>(96 * 72)};
  add_box(sel, {30, 25, 66, 50});
  apply_cut(cut,
            *classify_view(testdata::context(), *scene_, cut, cut.views[0], sel, kDefaultTolerance),
            {});
  const glm::dvec3 e = scene_->components[1].camera.eyep;
  const glm::dmat4 about_e = glm::translate(glm::dmat4(1.0), e);
  const glm::dmat4 rigid = glm::translate(glm::dmat4(1.0), glm::dvec3(0.2, 0, 0.1)) * about_e *
                           glm::rotate(glm::dmat4(1.0), 0.2, glm::dvec3(0, 1, 0)) *
                           glm::translate(glm::dmat4(1.0), -e);
  const glm::dmat4 similar = rigid * about_e * glm::scale(glm::dmat4(1.0), glm::dvec3(1.3)) *
                             glm::translate(glm::dmat4(1.0), -e);
  const glm::dmat4 stretched = about_e * glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, 1.15, 1.0)) *
                               glm::translate(glm::dmat4(1.0), -e);
  const std::pair<const char*, glm::dmat4> placements[] = {
      {"rigid", rigid}, {"similar", similar}, {"stretched", stretched}};
  for (const auto& [what, m] : placements) {
    const bool is_rigid = m == rigid;
    State state = cut;
    state.layers[0].sublayers[0].world_from_object = m;
    const fs::path out = *dir_ / (std::string("flat-") + what);
    auto st = export_scene(testdata::context(), scenes(), state, out, false);
    ASSERT_TRUE(st) << st.error().message;
    EXPECT_EQ(st->components, 3u);
    const Scene flat = *load_scene(out / "scene.json");
    ASSERT_EQ(flat.components.size(), 3u);
    EXPECT_EQ(flat.components[0].depth_kind, DepthKind::kZ);
    for (RenderMode mode : {RenderMode::kPoint, RenderMode::kTriangle}) {
      if (!is_rigid && mode == RenderMode::kTriangle) continue;
      RenderSettings rs;
      rs.mode = mode;
      for (const ComponentInfo& c : scene_->components) {
        auto want = render_scene(testdata::context(), *scene_, state, c.camera, rs, {},
                                 *parse_references("all"));
        auto got = render_scene(testdata::context(), flat, initial_state(flat), c.camera, rs, {},
                                *parse_references("all"));
        ASSERT_TRUE(want && got);
        EXPECT_GE(psnr(got->result.color, want->result.color), 45.0)
            << c.name << " " << what << " mode " << int(mode);
      }
    }
  }
  State none = initial_state(*scene_);
  for (const ComponentInfo& c : scene_->components) none.render.disabled.push_back(c.name);
  auto e2 = export_scene(testdata::context(), scenes(), none, *dir_ / "none", false);
  ASSERT_FALSE(e2);
  EXPECT_NE(e2.error().message.find("draws nothing"), std::string::npos) << e2.error().message;
  EXPECT_FALSE(fs::exists(*dir_ / "none"));
}

}  // namespace
}  // namespace ibr
