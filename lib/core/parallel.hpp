// Running independent tasks, or fixed bands of rows, on a few threads: the one thread splitter
// of the library. Each task or band writes only its own result slot, so the results (and the
// bytes built from them) do not depend on the thread count or on the order tasks finish in.
// Everywhere a thread count is asked for, 0 (or less) means hardware_threads(): the
// process's thread budget where one is set (set_thread_budget), else the hardware's count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

namespace ibr {

// The process's thread budget, as set_thread_budget() left it (0: none set).
inline std::atomic<int>& thread_budget_slot() {
  static std::atomic<int> budget{0};
  return budget;
}

// Caps every thread count that asks for the default ("the hardware's", below) at n threads
// for the rest of the process (n <= 0: the hardware's count again); a tool's --threads. Call
// it before the work starts: a pool already made (OpenEXR's, on the first EXR read) keeps its
// size. Results do not depend on it (the splitters below), only the time does.
inline void set_thread_budget(int n) {
  thread_budget_slot() = std::max(n, 0);
}

// The default thread count: set_thread_budget()'s budget, else the hardware's (at least 1).
inline int hardware_threads() {
  if (const int b = thread_budget_slot().load(); b > 0) return b;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// The thread count for `rows` rows split in bands: `requested` (<= 0: hardware_threads()), at
// most one per `min_rows` rows, at least 1.
inline int band_threads(int requested, int rows, int min_rows = 16) {
  const int t = requested > 0 ? requested : hardware_threads();
  return std::max(1, std::min(t, rows / min_rows));
}

// Calls body(t) for every t in [0, threads) (<= 0: hardware_threads()), each on its own
// thread, t = 0 on the caller's. body must not throw.
template <class F>
void run_threads(int threads, F&& body) {
  if (threads <= 0) threads = hardware_threads();
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back([&body, t] { body(t); });
  body(0);
  for (std::thread& th : pool) th.join();
}

// Calls body(t, begin, end) for the `threads` bands of [0, n) (<= 0: hardware_threads()),
// band t = [n t / threads, n (t + 1) / threads), each on its own thread (band 0 on the
// caller's). Band bounds depend only on n and the thread count; results concatenated in band
// order are the same for every thread count. body must not throw.
template <class F>
void for_each_band(int n, int threads, F&& body) {
  if (threads <= 0) threads = hardware_threads();
  run_threads(threads, [&](int t) {
    body(t, int(std::int64_t(n) * t / threads), int(std::int64_t(n) * (t + 1) / threads));
  });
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
