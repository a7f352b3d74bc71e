// Shared by the fuzz targets (fuzz/*.cpp): the input as text, a property check that aborts
// (so libFuzzer and the replay programs report it as a crash), and a per-process scratch folder
// with a few tiny image files for the parsers that look files up. Header-only: each target is
// one .cpp, built with libFuzzer (-DIBR_FUZZ=ON, build-fuzz/) or with replay_main.cpp (build/).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/image.hpp"
#include "core/image_plugin.hpp"

namespace ibr::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

[[noreturn]] inline void property_failed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: fuzz property failed: %s\n", file, line, what);
  std::abort();
}

// A property of the parser that must hold for every input (not an input error: those are
// Results). Failing it aborts the process.
#define FUZZ_CHECK(cond) \
  ((cond) ? void(0) : ::ibr::fuzz::property_failed(#cond, __FILE__, __LINE__))

inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) property_failed("cannot write the scratch file", __FILE__, __LINE__);
}

// The process's own scratch folder ($TMPDIR/ibr-fuzz-XXXXXX), made on first use and removed at
// exit (a crashed run leaves it behind), holding (all 4x3 pixels):
//   c.png     8-bit RGB color image
//   d.exr     float z-depth, 2 everywhere
//   d.bin     a COLMAP dense depth map ("4&3&1&" and 12 float32), 2 everywhere
//   dcam.exr  range depth 2 with the thesis' header attributes ibr:eyep and ibr:P
// The seeds of the targets that look files up name these, so the fuzzer starts from inputs
// that get past the file lookups; every other name fails cleanly (no such file).
class Scratch {
 public:
  static const Scratch& get() {
    static const Scratch* s = new Scratch;  // never destroyed: the exit handler still uses it
    return *s;
  }
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path operator/(const std::string& name) const { return dir_ / name; }

 private:
  Scratch() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "ibr-fuzz-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) property_failed("mkdtemp", __FILE__, __LINE__);
    dir_ = tmpl;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(get().dir_, ec);
    });
    Image color(4, 3, 3);
    for (std::size_t k = 0; k < color.pixels.size(); ++k) color.pixels[k] = float(k % 5) / 4;
    const Image depth(4, 3, 1, 2.f);
    WriteOptions cam;
    cam.double_attributes["ibr:eyep"] = {0, 0, 0};
    cam.double_attributes["ibr:P"] = {0.25, 0, -0.5, 0, 0.25, -0.375, 0, 0, 1};
    if (!write_image(dir_ / "c.png", color) || !write_image(dir_ / "d.exr", depth) ||
        !write_image(dir_ / "dcam.exr", depth, cam)) {
      property_failed("cannot write the scratch images", __FILE__, __LINE__);
    }
    std::string bin = "4&3&1&";
    for (float v : depth.pixels) bin.append(reinterpret_cast<const char*>(&v), sizeof v);
    write_file(dir_ / "d.bin", bin);
  }
  std::filesystem::path dir_;
};

// The one-time work of the targets that look files up, for their LLVMFuzzerInitialize: makes
// the scratch folder and loads the OpenImageIO plugin (dlopen of some 250 libraries, a second
// or more under the sanitizers). Done inside the first input that names a file neither PNG
// nor EXR, it counted against libFuzzer's per-input -timeout and, on a loaded machine, went
// past it. A plugin that cannot be loaded is not an error here: the inputs then fail cleanly.
inline int start() {
  Scratch::get();
  (void)ibr::detail::load_oiio_plugin();
  return 0;
}

}  // namespace ibr::fuzz
