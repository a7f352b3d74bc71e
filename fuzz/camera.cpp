// Fuzz target camera: feeds the input as a stand-alone camera file (ibr-render --camera, the
// display views of ibr-view): once as a file through read_camera_file (the tools' reader,
// parse_json's limits included), and once parsed by parse_json and given to camera_from_json
// (parse_camera) at the file's own width and height when they are valid, 64x48 otherwise.
// Checks: no crash, no undefined behaviour, no unbounded memory or time; both agree; a camera
// that parses is finite and, written back with camera_to_json (the thesis form in canonical
// scale, what states store) and re-read from that text, gives the same bytes again.
#include "camera/camera.hpp"

#include <cmath>
#include <string>

#include "core/json_io.hpp"
#include "fuzz.hpp"

namespace {

bool finite(const ibr::Camera& c) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(c.eyep[k])) return false;
    for (int r = 0; r < 3; ++r) {
      if (!std::isfinite(c.P[k][r])) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  return ibr::fuzz::start();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& scratch = ibr::fuzz::Scratch::get();
  const std::string text = ibr::fuzz::text_of(data, size);
  const std::filesystem::path file = scratch / "camera.json";
  ibr::fuzz::write_file(file, text);
  auto from_file = ibr::read_camera_file(file);

  auto j = ibr::parse_json(text, "camera.json");
  if (!j) {
    FUZZ_CHECK(!from_file);
    return 0;
  }
  int w = 64, h = 48;
  bool sized = false;
  if (j->is_object() && j->contains("width") && j->contains("height") &&
      (*j)["width"].is_number_integer() && (*j)["height"].is_number_integer()) {
    const long long jw = (*j)["width"].get<long long>(), jh = (*j)["height"].get<long long>();
    if (jw >= 1 && jw <= 65536 && jh >= 1 && jh <= 65536) w = int(jw), h = int(jh), sized = true;
  }
  auto cam = ibr::camera_from_json(*j, w, h, "camera.json");
  FUZZ_CHECK(bool(from_file) == (sized && cam));
  if (from_file) FUZZ_CHECK(from_file->eyep == cam->eyep && from_file->P == cam->P);
  if (!cam) return 0;
  FUZZ_CHECK(finite(*cam) && cam->width == w && cam->height == h);

  const std::string once = ibr::dump_json(ibr::camera_to_json(*cam));
  auto j2 = ibr::parse_json(once, "camera_to_json");
  FUZZ_CHECK(j2);
  auto again = ibr::camera_from_json(*j2, w, h, "camera_to_json");
  FUZZ_CHECK(again);
  FUZZ_CHECK(ibr::dump_json(ibr::camera_to_json(*again)) == once);
  return 0;
}
