#include "support/room.hpp"

#include <gtest/gtest.h>

#include "core/file_io.hpp"
#include "edit/cut.hpp"
#include "edit/take.hpp"
#include "pipeline/scene_render.hpp"
#include "scene/pack.hpp"
#include "support/test_context.hpp"
#include "synth/depth_noise.hpp"
#include "synth/raster.hpp"
#include "synth/write.hpp"

namespace ibr::testdata {

namespace fs = std::filesystem;

Room make_room(const fs::path& dir, synth::Layout layout, int views, gl::Context& gl,
               const char* noise) {
  EXPECT_TRUE(synth::write_scene("dining", dir, views, 640, 480, layout, gl::Backend::kAuto,
                                 *synth::parse_depth_noise(noise)));
  fs::path manifest = dir / "scene.json";
  if (std::string(noise) != "none") {
    const Json doc = *parse_json(*read_text_file(manifest, JsonLimits{}.max_bytes), manifest);
    EXPECT_TRUE(pack_scene(*scene_from_json(doc, manifest), doc, dir / "packed"));
    manifest = dir / "packed" / "scene.json";
  }
  Room room{*synth::make_scene("dining"), *load_scene(manifest), {}};
  for (const ComponentInfo& c : room.scene.components)
    room.ids.push_back(synth::rasterize(room.truth, c.camera, gl)->object);
  return room;
}

float object_id(const Room& room, const std::string& name) {
  for (const synth::Object& o : room.truth.objects) {
    if (o.name == name) return o.id;
  }
  ADD_FAILURE() << "no object " << name;
  return -1;
}

Selection truth_selection(const Room& room, const Camera& view, float id, gl::Context& gl) {
  const Image ids = synth::rasterize(room.truth, view, gl)->object;
  Selection sel{view.width, view.height, std::vector<std::uint8_t>(ids.pixels.size())};
  for (std::size_t p = 0; p < ids.pixels.size(); ++p) sel.selected[p] = ids.pixels[p] == id;
  return sel;
}

State cut_object(const Room& room, State state, const DisplayView& view, float id, bool whole,
                 bool more, gl::Context& gl) {
  const DrawSelection best{view.camera, {}};
  const DrawList list = *load_draw_list(pool(), room.scene, state, {}, &best);
  const RenderResult shown = *render_view(context(), state, list, view.camera);
  const Selection sel = truth_selection(room, view.camera, id, gl);
  TakeRequest request;
  request.view = &view, request.selection = &sel, request.zbuffer = &shown.z;
  request.whole = whole, request.shown = &shown.color;
  auto t = take(context(), state, list, request);
  EXPECT_TRUE(t) << t.error().message;
  apply_cut(state, t->hits, {false, more});
  return state;
}

}  // namespace ibr::testdata
