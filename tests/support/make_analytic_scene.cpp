// make-analytic-scene FORMAT DIR [N] [WIDTH HEIGHT]: writes the analytic test scene (see
// analytic.hpp) as FORMAT = native | transforms | colmap | list, or transforms-sky (the top
// fifth of every image sky at Blender's 1e10).
#include <iostream>
#include <string>

#include "support/analytic.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: make-analytic-scene native|transforms|colmap|list DIR [N] [W H]\n";
    return 2;
  }
  std::string format = argv[1];
  int n = argc > 3 ? std::stoi(argv[3]) : 3;
  int w = argc > 5 ? std::stoi(argv[4]) : 160, h = argc > 5 ? std::stoi(argv[5]) : 120;
  namespace td = ibr::testdata;
  ibr::Status s = format == "native"           ? td::write_native_scene(argv[2], n, w, h)
                  : format == "transforms"     ? td::write_transforms_scene(argv[2], n, w, h)
                  : format == "transforms-sky" ? td::write_transforms_scene(argv[2], n, w, h, 1e10)
                  : format == "colmap"         ? td::write_colmap_scene(argv[2], n, w, h)
                  : format == "list"           ? td::write_list_scene(argv[2], n, w, h)
                                               : ibr::Status(ibr::fail("unknown format " + format));
  if (!s) {
    std::cerr << "make-analytic-scene: error: " << s.error().message << "\n";
    return 1;
  }
  return 0;
}
