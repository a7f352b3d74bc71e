// Fuzz target colmap_depth: the COLMAP dense depth map header ("WIDTH&HEIGHT&CHANNELS&" then
// float32 data) that manifests may name as depth (*.bin). The input is written to the process's
// scratch folder as x.bin and read by read_depth_file (what loading a component does), and its
// header by scene_from_json for a manifest pairing it with the 4x3 c.png (what loading a
// manifest does). Checks: no crash, no undefined behaviour, no unbounded memory or time (the
// header may not make the reader allocate more than the file holds); a map that reads has one
// channel and exactly its header's size, and the manifest loads exactly when it is 4x3.
#include <string>

#include "core/json_io.hpp"
#include "fuzz.hpp"
#include "scene/scene.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  return ibr::fuzz::start();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& scratch = ibr::fuzz::Scratch::get();
  const std::filesystem::path bin = scratch / "x.bin";
  ibr::fuzz::write_file(bin, ibr::fuzz::text_of(data, size));
  auto img = ibr::read_depth_file(bin, "");
  if (img) {
    FUZZ_CHECK(img->channels == 1 && img->width > 0 && img->height > 0);
    FUZZ_CHECK(img->pixels.size() == std::size_t(img->width) * img->height);
    FUZZ_CHECK(img->pixels.size() * sizeof(float) <= size);
  }
  static const ibr::Json manifest = ibr::Json::parse(R"({
    "ibr_scene": 1,
    "components": [{"name": "a", "color": "c.png", "depth": "x.bin", "depth_kind": "z",
                    "camera": {"look_at": {"eye": [0, 0, 0], "target": [0, 0, 1],
                                           "up": [0, -1, 0], "fov_deg": 60}}}]
  })");
  auto s = ibr::scene_from_json(manifest, scratch / "scene.json");
  FUZZ_CHECK(bool(s) == (img && img->width == 4 && img->height == 3));
  return 0;
}
