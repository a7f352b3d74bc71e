#include "synth/write.hpp"

#include "core/file_io.hpp"
#include "core/image.hpp"
#include "core/json_io.hpp"
#include "gl/context.hpp"
#include "synth/raster.hpp"
#include "synth/synth.hpp"

namespace ibr::synth {

namespace fs = std::filesystem;

Result<WriteStats> write_scene(const std::string& name, const fs::path& dir, int views, int width,
                               int height, Layout layout, gl::Backend backend,
                               const DepthNoise& noise) {
  if (views < 1 || views > 256)
    return fail("view count " + std::to_string(views) + " is outside 1..256");
  if (width < 8 || height < 8 || width > 8192 || height > 8192) {
    return fail("view size " + std::to_string(width) + "x" + std::to_string(height) +
                " is outside 8x8 .. 8192x8192");
  }
  IBR_TRY(scene, make_scene(name));
  std::vector<View> vs = reference_views(name, views, width, height, layout);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fail(dir.string() + ": cannot create folder: " + ec.message());
  IBR_TRY(context, gl::create_context(backend));
  Json comps = Json::array();
  for (const View& v : vs) {
    IBR_TRY(cam, camera_from_json(v.camera, width, height, v.name));
    IBR_TRY(r, rasterize(scene, cam, *context));
    IBR_CHECK(write_image(dir / (v.name + ".png"), r.color));
    WriteOptions z;
    z.channel_names = {"Z"};
    const Image exact = depth_of(r, cam, v.depth_kind);
    if (noise.none()) {
      IBR_CHECK(write_image(dir / (v.name + "_depth.exr"), exact, z));
    } else {
      const std::uint32_t k = std::uint32_t(&v - vs.data());
      IBR_CHECK(write_image(dir / (v.name + "_depth.exr"),
                            noisy_depth(exact, cam, v.depth_kind, noise, k), z));
      IBR_CHECK(write_image(dir / (v.name + "_depth_exact.exr"), exact, z));
    }
    WriteOptions o;
    o.channel_names = {"object"};
    IBR_CHECK(write_image(dir / (v.name + "_object.exr"), r.object, o));
    Json comp{{"name", v.name},
              {"color", v.name + ".png"},
              {"depth", v.name + "_depth.exr"},
              {"depth_kind", v.depth_kind == DepthKind::kRange ? "range" : "z"},
              {"depth_channel", "Z"},
              {"camera", v.camera}};
    if (!noise.model.exact()) {
      const DepthUncertainty& u = noise.model;
      comp["depth_uncertainty"] = Json{{"sigma", {u.a, u.b, u.c}}, {"step", u.step}};
    }
    comps.push_back(std::move(comp));
  }
  Json manifest{{"ibr_scene", 1}, {"name", name}, {"units", scene.units}, {"components", comps}};
  IBR_CHECK(write_file_atomic(dir / "scene.json", dump_json(manifest)));
  return WriteStats{vs.size(), scene.mesh.indices.size() / 3};
}

Status write_ground_truth(const std::string& name, const Camera& camera,
                          const GroundTruthOptions& o, const fs::path& out) {
  const std::string ext = out.extension().string();
  if (ext != ".png" && ext != ".exr") return fail(out.string() + ": output must be .png or .exr");
  if ((o.z || o.object) && ext != ".exr") return fail(out.string() + ": AOVs need an .exr output");
  IBR_CHECK(check_writable_target(out));
  IBR_TRY(scene, make_scene(name));
  for (const std::string& obj : o.without) IBR_CHECK(remove_object(scene, obj));
  IBR_TRY(context, gl::create_context(o.backend));
  IBR_TRY(r, rasterize(scene, camera, *context));
  std::vector<std::string> names = {"R", "G", "B", "A"};
  if (o.z) names.push_back("Z");
  if (o.object) names.push_back("object");
  const int nc = int(names.size());
  Image img(camera.width, camera.height, nc);
  for (std::size_t p = 0, n = std::size_t(camera.width) * camera.height; p < n; ++p) {
    float* px = &img.pixels[p * nc];
    for (int c = 0; c < 3; ++c) px[c] = r.color.pixels[3 * p + c];
    px[3] = r.z.pixels[p] > 0 ? 1.f : 0.f;
    int c = 4;
    if (o.z) px[c++] = r.z.pixels[p];
    if (o.object) px[c++] = r.object.pixels[p];
  }
  WriteOptions opt;
  opt.channel_names = names;
  return write_image(out, img, opt);
}

}  // namespace ibr::synth
