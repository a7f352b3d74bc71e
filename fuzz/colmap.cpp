// Fuzz target colmap: the COLMAP text model of ibr-scene --from-colmap. The input is cameras.txt,
// a NUL byte, then images.txt (no NUL: both are the input). Each goes to its pure parser
// (parse_colmap_cameras, parse_colmap_images), and every image whose CAMERA_ID is known is made
// a camera (camera_from_pinhole, as the manifest's pinhole form is read). When both parse, the
// two files are also written to the process's scratch folder (sparse/) and the whole importer
// runs (manifest_from_colmap), with images/ and depth/ holding c.png and c.exr (4x3), the name
// the seeds use. Checks: no crash, no undefined behaviour, no unbounded memory or time; parsed
// cameras have finite parameters, names are UTF-8, poses are finite rigid motions (orthonormal
// within 1e-9, last row 0 0 0 1); a manifest the importer returns is accepted again from its text
// form.
#include <cmath>
#include <string>

#include "camera/camera.hpp"
#include "core/json_io.hpp"
#include "fuzz.hpp"
#include "scene/importers.hpp"
#include "scene/scene.hpp"

namespace {

namespace fs = std::filesystem;

// The importer's scratch layout, made once.
struct Layout {
  fs::path sparse, images, depth;
  Layout() {
    const auto& scratch = ibr::fuzz::Scratch::get();
    sparse = scratch / "sparse", images = scratch / "images", depth = scratch / "depth";
    for (const fs::path& d : {sparse, images, depth}) fs::create_directories(d);
    fs::copy_file(scratch / "c.png", images / "c.png");
    fs::copy_file(scratch / "d.exr", depth / "c.exr");
  }
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  return ibr::fuzz::start();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Layout layout;
  const std::string input = ibr::fuzz::text_of(data, size);
  const std::size_t nul = input.find('\0');
  const std::string cameras = input.substr(0, nul);
  const std::string images = nul == std::string::npos ? std::string() : input.substr(nul + 1);

  auto cams = ibr::parse_colmap_cameras(cameras, "cameras.txt");
  if (cams) {
    FUZZ_CHECK(!cams->empty());
    for (const auto& [id, c] : *cams) {
      FUZZ_CHECK(std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) &&
                 std::isfinite(c.cy));
    }
  }
  auto ims = ibr::parse_colmap_images(images, "images.txt");
  if (ims) {
    FUZZ_CHECK(!ims->empty());
    for (const ibr::ColmapImage& im : *ims) {
      const glm::dmat4& m = im.world_from_camera;
      FUZZ_CHECK(!im.name.empty() && im.line > 0 && ibr::is_utf8(im.name));
      FUZZ_CHECK(m[0][3] == 0 && m[1][3] == 0 && m[2][3] == 0 && m[3][3] == 1);
      const glm::dmat3 r(m), should_be_identity = glm::transpose(r) * r;
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) {
          FUZZ_CHECK(std::abs(should_be_identity[c][k] - (c == k)) < 1e-9);
        }
      }
      if (!cams) continue;
      auto c = cams->find(im.camera_id);
      if (c == cams->end()) continue;
      ibr::Pinhole ph{
          c->second.fx, c->second.fy, c->second.cx, c->second.cy, m, ibr::CameraAxes::kOpenCV};
      (void)ibr::camera_from_pinhole(ph, c->second.width, c->second.height);
    }
  }
  if (!cams || !ims) return 0;

  ibr::fuzz::write_file(layout.sparse / "cameras.txt", cameras);
  ibr::fuzz::write_file(layout.sparse / "images.txt", images);
  ibr::ColmapImport in;
  in.sparse_dir = layout.sparse, in.image_dir = layout.images, in.depth_dir = layout.depth;
  const fs::path out = ibr::fuzz::Scratch::get() / "scene.json";
  auto m = ibr::manifest_from_colmap(in, out);
  if (!m) return 0;
  auto j = ibr::parse_json(ibr::dump_json(*m), out.string());
  FUZZ_CHECK(j && ibr::scene_from_json(*j, out));
  return 0;
}
