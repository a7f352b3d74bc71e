// bench-normals: normals_from_z (thesis §6.3.1, the first step of re-lighting) on a SIZE x
// SIZE analytic display z-buffer, a sphere in front of a plane (60° field of view).
// Prints one JSON object with the median wall-clock milliseconds per call over REPEATS runs
// on 2 threads (the default) and on 1, the median CPU milliseconds (all threads; meaningful
// on a loaded machine) and whether both gave the same map.
// usage: bench-normals [REPEATS] [SIZE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include "bench_stats.hpp"
#include "core/conventions.hpp"
#include "render/normals.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the whole process (all threads), for a machine shared with other work.
double cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

using ibr::bench::median;

}  // namespace

int main(int argc, char** argv) {
  using namespace ibr;
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 21;
  const int size = argc > 2 ? std::atoi(argv[2]) : 1024;
  if (size < 16 || repeats < 1) {
    std::fprintf(stderr, "usage: bench-normals [REPEATS >= 1] [SIZE >= 16]\n");
    return 2;
  }
  const Camera cam =
      *camera_from_look_at(LookAt{{0.3, 0.2, 6}, {0, 0, 0}, {0, 1, 0}, 60}, size, size);
  // z-depth of the sphere (center 0, radius 1.5) in front of the plane z = -2, per pixel ray.
  Image z(size, size, 1);
  std::uint64_t valid = 0;
  for (int j = 0; j < size; ++j) {
    for (int i = 0; i < size; ++i) {
      const glm::dvec3 r = cam.ray(pixel_center(i), pixel_center(j)), oc = cam.eyep;
      const double a = glm::dot(r, r), b = glm::dot(oc, r), c = glm::dot(oc, oc) - 1.5 * 1.5;
      const double disc = b * b - a * c;
      double s = disc >= 0 ? (-b - std::sqrt(disc)) / a : -1;
      if (!(s > 0)) s = r.z != 0 ? (-2 - cam.eyep.z) / r.z : -1;
      if (s > 0) z.at(i, j) = float(s), ++valid;
    }
  }
  ThreadPool pool;
  std::vector<double> ms1, ms2, cpu1, cpu2;
  NormalMap m1, m2;
  for (int k = 0; k < repeats; ++k) {
    const double c0 = cpu_ms();
    auto t0 = Clock::now();
    m1 = normals_from_z(z, cam, pool, kDefaultNormalThreshold, 1);
    auto t1 = Clock::now();
    const double c1 = cpu_ms();
    m2 = normals_from_z(z, cam, pool);
    auto t2 = Clock::now();
    const double c2 = cpu_ms();
    ms1.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    ms2.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    cpu1.push_back(c1 - c0);
    cpu2.push_back(c2 - c1);
  }
  std::uint64_t with_normal = 0;
  for (const glm::vec3& n : m2.n) with_normal += n != glm::vec3(0.f);
  const bool same = std::memcmp(m1.n.data(), m2.n.data(), m1.n.size() * sizeof(glm::vec3)) == 0;
  std::printf(
      "{\"size\": %d, \"repeats\": %d, \"pixels_valid\": %llu, \"pixels_with_normal\": %llu,\n"
      " \"normals_from_z\": {\"ms_median\": %.3f, \"cpu_ms_median\": %.3f},\n"
      " \"normals_from_z_1_thread\": {\"ms_median\": %.3f, \"cpu_ms_median\": %.3f, "
      "\"same_map\": %s},\n"
      " \"mpixels_per_s\": %.1f}\n",
      size, repeats, (unsigned long long)valid, (unsigned long long)with_normal, median(ms2),
      median(cpu2), median(ms1), median(cpu1), same ? "true" : "false",
      double(size) * size / median(ms2) / 1e3);
  return 0;
}
