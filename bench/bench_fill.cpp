// bench-fill: how well a fill (ibr-fill, docs/design.md §6.11) gives back what a removed object
// hid. Renders each state as ibr-render does by default (triangles, near holes filled) from
// every reference camera of an ibr-synth scene and from a view between each two consecutive
// references (the first one's orientation), and compares, in the region the object covers in
// that view, against the scene's ground truth without the object. Prints CSV, one line per
// state and view:
//   state,view,kind,psnr_db,seen_psnr_db
// kind: reference | novel; psnr_db: 8-bit sRGB over the region, holes count as black;
// seen_psnr_db: the same over the part of the region whose surface (without the object) some
// reference other than the view's own photographed.
// usage: bench-fill SCENE.json OBJECT STATE.json...
#include <cstdio>
#include <string>
#include <vector>

#include "pipeline/scene_render.hpp"
#include "state/state.hpp"
#include "support/region_score.hpp"
#include "synth/raster.hpp"
#include "synth/synth.hpp"

namespace {

using namespace ibr;

int error_exit(const std::string& what) {
  std::fprintf(stderr, "bench-fill: error: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: bench-fill SCENE.json OBJECT STATE.json...\n");
    return 2;
  }
  auto scene = load_scene(argv[1]);
  if (!scene) return error_exit(scene.error().message);
  const std::string object = argv[2];
  auto truth = synth::make_scene(scene->name);
  if (!truth) return error_exit(truth.error().message);
  synth::Scene without = *truth;
  if (auto ok = synth::remove_object(without, object); !ok) return error_exit(ok.error().message);
  float id = -1;
  for (const synth::Object& o : truth->objects) id = o.name == object ? o.id : id;
  auto gl = gl::create_context();
  if (!gl) return error_exit(gl.error().message);
  std::vector<Camera> views;
  std::vector<int> own;  // the reference a view is, or -1
  for (std::size_t c = 0; c < scene->components.size(); ++c) {
    views.push_back(scene->components[c].camera);
    own.push_back(int(c));
  }
  for (std::size_t c = 0; c + 1 < scene->components.size(); ++c) {
    Camera v = scene->components[c].camera;
    v.eyep = 0.5 * (v.eyep + scene->components[c + 1].camera.eyep);
    views.push_back(v);
    own.push_back(-1);
  }
  std::vector<Camera> refs;
  std::vector<Image> ref_z;
  for (const ComponentInfo& c : scene->components) {
    refs.push_back(c.camera);
    ref_z.push_back(synth::rasterize(*truth, c.camera, **gl)->z);
  }
  RenderContext ctx;
  std::printf("state,view,kind,psnr_db,seen_psnr_db\n");
  for (int a = 3; a < argc; ++a) {
    auto state = read_state(argv[a], *scene);
    if (!state) return error_exit(state.error().message);
    for (std::size_t v = 0; v < views.size(); ++v) {
      const Camera& cam = views[v];
      const synth::Raster full = *synth::rasterize(*truth, cam, **gl);
      const synth::Raster bare = *synth::rasterize(without, cam, **gl);
      std::vector<std::uint8_t> region(full.object.pixels.size());
      for (std::size_t p = 0; p < region.size(); ++p) region[p] = full.object.pixels[p] == id;
      const std::vector<std::uint8_t> seen =
          testdata::seen_by_references(cam, bare.z, region, refs, ref_z, own[v]);
      RenderSettings rs;
      rs.fill_holes = HoleFill::kNear;
      auto r = render_scene(ctx, *scene, *state, cam, rs, {});
      if (!r) return error_exit(r.error().message);
      std::printf("%s,%zu,%s,%.2f,%.2f\n", argv[a], v, own[v] >= 0 ? "reference" : "novel",
                  testdata::region_psnr(r->result.color, bare.color, region),
                  testdata::region_psnr(r->result.color, bare.color, seen));
    }
  }
  return 0;
}
