// Fuzz target transforms: feeds the input as a nerfstudio / instant-ngp transforms.json to the
// importer of ibr-scene --from-transforms (manifest_from_transforms), written to the process's
// scratch folder: the importer reads it with read_json_file (parse_json's limits) and looks up
// the frames' images there; the seeds name its tiny c.png (color) and d.exr (depth), every other
// name fails cleanly as missing. Checks: no crash, no undefined behaviour, no unbounded memory
// or time; a manifest it returns survives its text form: dump_json, parse_json and
// scene_from_json again accept it (the importer promises only manifests that ibr accepts).
#include <string>

#include "core/json_io.hpp"
#include "fuzz.hpp"
#include "scene/importers.hpp"
#include "scene/scene.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  return ibr::fuzz::start();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& scratch = ibr::fuzz::Scratch::get();
  const std::filesystem::path in = scratch / "transforms.json", out = scratch / "scene.json";
  ibr::fuzz::write_file(in, ibr::fuzz::text_of(data, size));
  auto m = ibr::manifest_from_transforms(in, out);
  if (!m) return 0;
  auto j = ibr::parse_json(ibr::dump_json(*m), out.string());
  FUZZ_CHECK(j);
  auto s = ibr::scene_from_json(*j, out);
  FUZZ_CHECK(s && s->components.size() == (*m)["components"].size());
  return 0;
}
