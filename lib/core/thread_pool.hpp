// A persistent pool of worker threads: the threads every parallel splitter of the library
// (core/parallel.hpp) runs on. A RenderContext owns one for a process's renders
// (render/render_context.hpp); a one-shot load makes one for the call. Jobs from several
// threads at once, and jobs started from inside a job (nested), share the workers: the
// thread that starts a job always works on it too, so a job finishes even when every worker
// is busy elsewhere (no deadlock, no oversubscription), and while it waits for the workers to
// finish its job's last tasks it works on other jobs.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ibr {

// The hardware's thread count (at least 1): what a thread count of 0 means everywhere.
int hardware_threads();

class ThreadPool {
 public:
  // A pool of `threads` threads, the caller's included (threads - 1 workers, started by the
  // first job that can use them, so a process that never runs one starts none; <= 0: the
  // hardware's count).
  explicit ThreadPool(int threads = 0);
  ~ThreadPool();  // joins the workers (no job may be running)
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // The thread count: the most a job runs on at once.
  int size() const { return size_; }

  // Calls task(k) for every k in [0, n) and returns once all have returned. Tasks are handed
  // out one at a time, in order, to the calling thread and the idle workers, so uneven tasks
  // keep every thread busy; which thread runs a task is not fixed. task must not throw.
  void run(std::size_t n, const std::function<void(std::size_t)>& task);

 private:
  struct Job {
    const std::function<void(std::size_t)>* task;
    std::size_t n;
    std::uint64_t order = 0;  // when it was started, in jobs_'s order; guarded by mutex_
    std::atomic<std::size_t> next{0};
    std::size_t finished = 0;  // guarded by mutex_
    int helpers = 0;           // workers inside work(); guarded by mutex_
  };
  // Runs the job's tasks until none is left; returns how many it ran.
  static std::size_t work(Job& job);
  // Works on the first queued job started after job `after` (0: any) with tasks left
  // (dropping the exhausted ones before it), the lock released meanwhile; false when there is
  // none. A thread that waits for its job helps only later ones: those nested in its tasks,
  // or other threads' since. An earlier job may be the one whose task it is inside, and such
  // a task may hold a lock another of its tasks takes (MeshCache's entries).
  bool help(std::unique_lock<std::mutex>& lock, std::uint64_t after);
  void loop();

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::deque<Job*> jobs_;  // started, with tasks left to hand out, in order
  std::uint64_t started_ = 0;
  int size_;
  bool stop_ = false;
  std::vector<std::thread> workers_;  // started by the first job that can use them
};

}  // namespace ibr
