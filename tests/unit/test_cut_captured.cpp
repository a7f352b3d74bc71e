// Cutting on captured depth (edit/classify.hpp, docs/design.md §3): the plate on the dining
// room's table, selected by its ground-truth mask in ref0's view, cut from the room with exact
// depth and from the room with ibr-synth's noisy depth (sigma 0.25% and 0.8% of z, flying
// pixels and holes at edges), packed as ibr-scene --pack packs it (fused). The cut must take
// the plate (residue: the plate's pixels with depth left in ref0, which sees it whole) and
// leave the table (collateral: of the pixels taken, over every reference, those of anything
// else), no worse than with exact depth at both levels. Cut as ibr-cut cuts (edit/take.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/file_io.hpp"
#include "edit/classify.hpp"
#include "edit/paint.hpp"
#include "edit/take.hpp"
#include "pipeline/scene_render.hpp"
#include "scene/pack.hpp"
#include "support/scratch.hpp"
#include "support/test_context.hpp"
#include "synth/depth_noise.hpp"
#include "synth/raster.hpp"
#include "synth/write.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

struct CutScore {
  double residue = 0, collateral = 0;
};

// The plate cut from the scene `manifest` (the room's references; `room` their ground truth);
// with `painted`, from the state where that cut's pixels were painted blue first (the hue test
// compares what the state shows: the paint).
CutScore cut_plate(const fs::path& manifest, const synth::Scene& room, gl::Context& gl,
                   bool painted = false) {
  const Scene scene = *load_scene(manifest);
  State state = initial_state(scene);
  float plate = 0;
  for (const synth::Object& o : room.objects) plate = o.name == "plate0" ? o.id : plate;
  const DisplayView view = state.views[0];  // ref0's camera
  const synth::Raster gt = *synth::rasterize(room, view.camera, gl);
  Selection sel{view.camera.width, view.camera.height,
                std::vector<std::uint8_t>(gt.object.pixels.size())};
  for (std::size_t p = 0; p < sel.selected.size(); ++p)
    sel.selected[p] = gt.object.pixels[p] == plate;
  // As ibr-cut takes it (edit/take.hpp): on captured depth a hit also has the hue shown.
  const auto take_plate = [&](const State& s) {
    const DrawList list = *load_draw_list(testdata::pool(), scene, s);
    const RenderResult shown = *render_view(testdata::context(), s, list, view.camera);
    TakeRequest request;
    request.view = &view, request.selection = &sel, request.zbuffer = &shown.z;
    request.shown = &shown.color;
    auto result = take(testdata::context(), s, list, request);
    EXPECT_TRUE(result) << result.error().message;
    return std::move(result->hits);
  };
  if (painted) commit_flat_paint(state, take_plate(state), glm::vec3(0.1f, 0.2f, 0.9f));
  const Hits cut = take_plate(state);
  const Hits* hits = &cut;
  std::uint64_t own_plate = 0, own_left = 0, taken = 0, wrong = 0;
  for (std::size_t c = 0; c < scene.components.size(); ++c) {
    const Image objects = synth::rasterize(room, scene.components[c].camera, gl)->object;
    const ComponentData d = *load_component(scene.components[c]);
    const Mask& hit = hits->masks[0][c];
    for (std::size_t p = 0; p < objects.pixels.size(); ++p) {
      if (!(d.disparity.pixels[p] > 0)) continue;
      const bool is_plate = objects.pixels[p] == plate, h = !hit.empty() && hit[p];
      taken += h, wrong += h && !is_plate;
      if (c == 0 && is_plate) ++own_plate, own_left += !h;
    }
  }
  EXPECT_GT(own_plate, 400u);
  return {double(own_left) / double(own_plate),
          double(wrong) / double(std::max<std::uint64_t>(taken, 1))};
}

TEST(CutCaptured, NoisyDepthTakesThePlateAndLeavesTheTable) {
  auto gl = gl::create_context();
  ASSERT_TRUE(gl);
  const synth::Scene room = *synth::make_scene("dining");
  const fs::path dir = testdata::scratch("cut_captured");
  auto write = [&](const std::string& name, const char* noise) {
    EXPECT_TRUE(synth::write_scene("dining", dir / name, 3, 320, 240, synth::Layout::kFront,
                                   gl::Backend::kAuto, *synth::parse_depth_noise(noise)));
    const fs::path manifest = dir / name / "scene.json";
    if (std::string(noise) == "none") return manifest;
    const Json doc = *parse_json(*read_text_file(manifest, JsonLimits{}.max_bytes), manifest);
    EXPECT_TRUE(pack_scene(*scene_from_json(doc, manifest), doc, dir / (name + "_packed")));
    return dir / (name + "_packed") / "scene.json";
  };
  const CutScore exact = cut_plate(write("exact", "none"), room, **gl);
  for (const char* noise : {"mvs", "0,0.008,0"}) {
    const CutScore noisy = cut_plate(write(noise[0] == 'm' ? "mvs" : "wide", noise), room, **gl);
    std::printf("%s: residue %.2f%% (exact %.2f%%), collateral %.2f%% (exact %.2f%%)\n", noise,
                100 * noisy.residue, 100 * exact.residue, 100 * noisy.collateral,
                100 * exact.collateral);
    // Measured: residue 0 at every level; collateral 0.51% exact, 0 at 0.25% and 0.8% (the
    // plate's rim, 1-2 cm above the table, is within the noise there: by depth alone the cut
    // took 0.15% and 0.56%; the hue test leaves that table). Before the slope term left out
    // the noise: 1.10% and 2.24%; before the fusion's color test, 0.15% and 1.11%.
    EXPECT_LE(noisy.residue, exact.residue + 0.005) << noise;
    EXPECT_LE(noisy.collateral, exact.collateral) << noise;
  }
  // A painted plate is cut as well: the hue the state shows is the paint's.
  const CutScore painted = cut_plate(dir / "mvs_packed" / "scene.json", room, **gl, true);
  std::printf("painted mvs: residue %.2f%%, collateral %.2f%%\n", 100 * painted.residue,
              100 * painted.collateral);
  EXPECT_LE(painted.residue, exact.residue + 0.005);
  EXPECT_LE(painted.collateral, exact.collateral);
}

}  // namespace
}  // namespace ibr
