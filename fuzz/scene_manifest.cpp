// Fuzz target scene_manifest: feeds the input as a scene manifest's text to the project's JSON
// reader (parse_json with its default depth and size limits, as ibr-scene --check and every
// tool reading -s do) and the document to scene_from_json, with the manifest in the process's
// scratch folder: the seeds name its tiny c.png, d.exr and d.bin, every other file name fails
// cleanly as missing. Then again with every component named in `skip`, so the camera forms are
// checked without the files. Checks: no crash, no undefined behaviour, no unbounded memory or
// time (ASan, UBSan, libFuzzer's limits); a scene that loads has components with unique names
// and finite cameras of positive size (skipped ones sized 1x1).
#include <cmath>
#include <set>
#include <string>

#include "core/json_io.hpp"
#include "fuzz.hpp"
#include "scene/scene.hpp"

namespace {

void check_scene(const ibr::Scene& s, bool skipped) {
  FUZZ_CHECK(!s.components.empty());
  std::set<std::string> names;
  for (const ibr::ComponentInfo& c : s.components) {
    FUZZ_CHECK(!c.name.empty() && names.insert(c.name).second);
    FUZZ_CHECK(c.camera.width > 0 && c.camera.height > 0);
    FUZZ_CHECK(!skipped || (c.skipped && c.camera.width == 1 && c.camera.height == 1));
    for (int k = 0; k < 3; ++k) {
      FUZZ_CHECK(std::isfinite(c.camera.eyep[k]));
      for (int r = 0; r < 3; ++r) FUZZ_CHECK(std::isfinite(c.camera.P[k][r]));
    }
    FUZZ_CHECK(c.depth_scale > 0 && std::isfinite(c.depth_scale));
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  return ibr::fuzz::start();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& scratch = ibr::fuzz::Scratch::get();
  auto j = ibr::parse_json(ibr::fuzz::text_of(data, size), "scene.json");
  if (!j) return 0;
  const std::filesystem::path manifest = scratch / "scene.json";
  if (auto s = ibr::scene_from_json(*j, manifest)) check_scene(*s, false);
  std::set<std::string> names;
  if (j->is_object() && j->contains("components") && (*j)["components"].is_array()) {
    for (const auto& c : (*j)["components"]) {
      if (c.is_object() && c.contains("name") && c["name"].is_string())
        names.insert(c["name"].get<std::string>());
    }
  }
  if (!names.empty()) {
    if (auto s = ibr::scene_from_json(*j, manifest, names)) check_scene(*s, true);
  }
  return 0;
}
