// bench-warp: the core of point mode and of classification (docs/design.md §4): warp and depth-test
// 3 reference images of SIZE x SIZE into a SIZE x SIZE depth buffer on the CPU.
// Prints one JSON object with the median over REPEATS runs of each variant, all measured in
// the same process so their ratios are meaningful on a noisy machine:
//   splat_depth  - the library path: vectorized incremental transform, branch-free z-test
//   splat_depth_2_threads - the same over two threads (row bands, buffers merged by max)
//   scalar       - for_each_warped_pixel (same arithmetic, one pixel at a time) + z-test
//   full_matrix  - a full 4x4 matrix-vector product per pixel (project_h) + z-test
// usage: bench-warp [SIZE] [REPEATS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

#include "bench_stats.hpp"
#include "support/analytic.hpp"
#include "warp/warp.hpp"

namespace {

using Clock = std::chrono::steady_clock;

using ibr::bench::median;

}  // namespace

int main(int argc, char** argv) {
  using namespace ibr;
  const int size = argc > 1 ? std::atoi(argv[1]) : 1024;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 21;
  if (size < 16 || repeats < 1) {
    std::fprintf(stderr, "usage: bench-warp [SIZE >= 16] [REPEATS >= 1]\n");
    return 2;
  }
  std::vector<Image> disp;
  std::vector<glm::dmat4> A;
  Camera display = *camera_from_look_at(testdata::view(3), size, size);
  std::uint64_t valid = 0;
  for (int k = 0; k < 3; ++k) {
    Camera c = *camera_from_look_at(testdata::view(2 * k), size, size);
    disp.push_back(disparity_map(c, testdata::render(c, DepthKind::kZ).depth, DepthKind::kZ, 1.0));
    A.push_back(warp_matrix(c, glm::dmat4(1.0), display));
    for (float v : disp.back().pixels) valid += v > 0;
  }

  auto zmax = [size](DepthBuffer& buf, double x, double y, double d) {
    if (!(x >= 0 && x < size && y >= 0 && y < size)) return;
    float& z = buf.disparity[std::size_t(int(y)) * size + int(x)];
    z = std::max(z, float(d));
  };
  struct Variant {
    const char* name;
    std::function<void(DepthBuffer&)> run;
    std::vector<double> ms;
    std::vector<float> result;
  };
  std::uint64_t landed = 0;
  ThreadPool pool2(2);
  std::vector<Variant> variants = {
      {"splat_depth",
       [&](DepthBuffer& buf) {
         landed = 0;
         for (int k = 0; k < 3; ++k) landed += splat_depth(A[k], disp[k], buf).pixels_landed;
       },
       {},
       {}},
      {"splat_depth_2_threads",
       [&](DepthBuffer& buf) {
         std::vector<SplatJob> jobs;
         for (int k = 0; k < 3; ++k) jobs.push_back({A[k], &disp[k]});
         splat_depth(jobs, buf, pool2, 2);
       },
       {},
       {}},
      {"scalar",
       [&](DepthBuffer& buf) {
         for (int k = 0; k < 3; ++k) {
           for_each_warped_pixel(
               A[k], disp[k], 0, size,
               [&](int, int, double x, double y, double d) { zmax(buf, x, y, d); });
         }
       },
       {},
       {}},
      {"full_matrix",
       [&](DepthBuffer& buf) {
         for (int k = 0; k < 3; ++k) {
           for (int j = 0; j < size; ++j) {
             for (int i = 0; i < size; ++i) {
               float dv = disp[k].at(i, j);
               if (!(dv > 0)) continue;
               Projected p = project_h(A[k], glm::dvec4(i + 0.5, j + 0.5, 1.0, dv));
               if (p.in_front) zmax(buf, p.x, p.y, 1.0 / p.z);
             }
           }
         }
       },
       {},
       {}},
  };
  for (int r = 0; r < repeats; ++r) {
    for (Variant& v : variants) {
      DepthBuffer buf(size, size);
      auto t0 = Clock::now();
      v.run(buf);
      v.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      v.result = std::move(buf.disparity);
    }
  }
  const double base = median(variants[0].ms);
  std::printf(
      "{\"size\": %d, \"references\": 3, \"repeats\": %d, \"pixels_valid\": %llu, "
      "\"pixels_landed\": %llu",
      size, repeats, (unsigned long long)valid, (unsigned long long)landed);
  for (const Variant& v : variants) {
    std::printf(
        ",\n \"%s\": {\"ms_median\": %.3f, \"ratio_to_splat_depth\": %.2f, "
        "\"same_buffer\": %s}",
        v.name, median(v.ms), median(v.ms) / base,
        v.result == variants[0].result ? "true" : "false");
  }
  std::printf(",\n \"mpixels_per_s\": %.1f}\n", valid / base / 1e3);
  return 0;
}
