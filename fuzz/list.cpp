// Fuzz target list: the thesis' list file of ibr-scene --from-list ("IMAGE DEPTH_CAMERA_EXR" per
// line, '#' comments). The input goes to the pure parser parse_list; when it parses, it is also
// written to the process's scratch folder and the whole importer runs (manifest_from_list),
// where the seeds name c.png and dcam.exr (range depth with ibr:eyep and ibr:P), every other
// name fails cleanly as missing. Checks: no crash, no undefined behaviour, no unbounded memory
// or time; entries are two nonempty UTF-8 paths without blanks, '#' or NUL on increasing lines; a
// manifest the importer returns is accepted again from its text form.
#include <string>

#include "core/json_io.hpp"
#include "fuzz.hpp"
#include "scene/importers.hpp"
#include "scene/scene.hpp"

namespace {

bool clean(const std::string& path) {
  return !path.empty() && path.find_first_of(std::string(" \t\n#\0", 5)) == std::string::npos &&
         ibr::is_utf8(path);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  return ibr::fuzz::start();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& scratch = ibr::fuzz::Scratch::get();
  const std::string text = ibr::fuzz::text_of(data, size);
  auto entries = ibr::parse_list(text, "list.txt");
  if (!entries) return 0;
  FUZZ_CHECK(!entries->empty());
  int last = 0;
  for (const ibr::ListEntry& e : *entries) {
    FUZZ_CHECK(e.line > last && clean(e.image) && clean(e.depth_camera));
    last = e.line;
  }
  const std::filesystem::path in = scratch / "list.txt", out = scratch / "scene.json";
  ibr::fuzz::write_file(in, text);
  auto m = ibr::manifest_from_list(in, out);
  if (!m) return 0;
  auto j = ibr::parse_json(ibr::dump_json(*m), out.string());
  FUZZ_CHECK(j && ibr::scene_from_json(*j, out));
  return 0;
}
