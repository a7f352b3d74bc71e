// core/thread_pool.hpp: a job is a counter of tasks handed out (atomic, so handing one out
// takes no lock) and a count of tasks finished; the job's thread waits, once it finds no task
// left, for the ones workers still run, and for those workers to leave the job, before the job
// (on its stack) goes.
#include "core/thread_pool.hpp"

#include <algorithm>

namespace ibr {

int hardware_threads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadPool::ThreadPool(int threads) : size_(threads <= 0 ? hardware_threads() : threads) {}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

std::size_t ThreadPool::work(Job& job) {
  std::size_t ran = 0;
  for (std::size_t k = job.next++; k < job.n; k = job.next++, ++ran) (*job.task)(k);
  return ran;
}

void ThreadPool::run(std::size_t n, const std::function<void(std::size_t)>& task) {
  if (n == 0) return;
  if (size_ == 1 || n == 1) {
    for (std::size_t k = 0; k < n; ++k) task(k);
    return;
  }
  Job job{&task, n};
  {
    std::lock_guard lock(mutex_);
    if (workers_.empty()) {  // the first job: the workers start (they wait for mutex_)
      for (int t = 1; t < size_; ++t) workers_.emplace_back([this] { loop(); });
    }
    job.order = ++started_;
    jobs_.push_back(&job);
  }
  wake_.notify_all();
  done_.notify_all();  // threads waiting for their own jobs help too
  const std::size_t ran = work(job);
  std::unique_lock lock(mutex_);
  job.finished += ran;
  // No task is left to hand out: the job leaves the queue (if no worker took it out yet).
  if (auto it = std::find(jobs_.begin(), jobs_.end(), &job); it != jobs_.end()) jobs_.erase(it);
  // While workers finish its last tasks, this thread works on later jobs (nested ones, whose
  // threads would otherwise run them alone), then sleeps.
  while (job.finished != n || job.helpers != 0) {
    if (!help(lock, job.order)) done_.wait(lock);
  }
}

bool ThreadPool::help(std::unique_lock<std::mutex>& lock, std::uint64_t after) {
  while (!jobs_.empty() && jobs_.front()->next.load() >= jobs_.front()->n) jobs_.pop_front();
  auto it = std::find_if(jobs_.begin(), jobs_.end(),
                         [&](const Job* j) { return j->order > after && j->next.load() < j->n; });
  if (it == jobs_.end()) return false;
  Job& other = **it;
  ++other.helpers;
  lock.unlock();
  const std::size_t ran = work(other);
  lock.lock();
  other.finished += ran;
  --other.helpers;
  if (other.finished == other.n && other.helpers == 0) done_.notify_all();
  return true;
}

void ThreadPool::loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
    if (stop_) return;
    if (!help(lock, 0)) jobs_.clear();  // every queued job is exhausted
  }
}

}  // namespace ibr
