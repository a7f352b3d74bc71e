// Running independent tasks, or fixed bands of rows, on a thread pool (core/thread_pool.hpp):
// the one thread splitter of the library. Each task or band writes only its own result slot,
// so the results (and the bytes built from them) do not depend on the pool's size, on the
// thread a task runs on or on the order tasks finish in.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "core/thread_pool.hpp"

namespace ibr {

// The band count for `rows` rows: `requested` (<= 0: the pool's size), at most one per
// `min_rows` rows, at least 1.
inline int band_threads(const ThreadPool& pool, int requested, int rows, int min_rows = 16) {
  const int t = requested > 0 ? requested : pool.size();
  return std::max(1, std::min(t, rows / min_rows));
}

// Calls body(t) for every t in [0, threads) (<= 0: the pool's size) on the pool. body must
// not throw.
template <class F>
void run_threads(ThreadPool& pool, int threads, F&& body) {
  if (threads <= 0) threads = pool.size();
  pool.run(std::size_t(threads), [&body](std::size_t t) { body(int(t)); });
}

// Calls body(t, begin, end) for the `threads` bands of [0, n) (<= 0: the pool's size), band
// t = [n t / threads, n (t + 1) / threads), on the pool. Band bounds depend only on n and the
// band count; results concatenated in band order are the same for every band count. body
// must not throw.
template <class F>
void for_each_band(ThreadPool& pool, int n, int threads, F&& body) {
  if (threads <= 0) threads = pool.size();
  run_threads(pool, threads, [&](int t) {
    body(t, int(std::int64_t(n) * t / threads), int(std::int64_t(n) * (t + 1) / threads));
  });
}

// Calls task(k) for every k in [0, n) on the pool, handed out one at a time, so uneven tasks
// (files of different sizes) keep every thread busy. task must not throw.
template <class F>
void for_each_task(ThreadPool& pool, std::size_t n, F&& task) {
  pool.run(n, [&task](std::size_t k) { task(k); });
}

}  // namespace ibr
