// Running independent tasks on a few threads. Each task writes only its own result slot, so
// the results (and the bytes built from them) do not depend on the thread count or on the
// order in which tasks finish.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace ibr {

// The hardware's thread count (at least 1).
inline int hardware_threads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Calls task(k) for every k in [0, n), on up to `threads` threads (0: hardware_threads());
// the calling thread takes part. Tasks are handed out one at a time, so uneven tasks (files of
// different sizes) keep every thread busy. task must not throw.
template <class F>
void for_each_task(std::size_t n, int threads, F&& task) {
  if (threads <= 0) threads = hardware_threads();
  const std::size_t workers = std::min<std::size_t>(std::size_t(threads), n);
  std::atomic<std::size_t> next{0};
  auto run = [&] {
    for (std::size_t k = next++; k < n; k = next++) task(k);
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(run);
  run();
  for (std::thread& t : pool) t.join();
}

}  // namespace ibr
