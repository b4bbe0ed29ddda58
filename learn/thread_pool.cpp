#include "learn/thread_pool.h"

#include <algorithm>

namespace nnfc::learn {

ThreadPool::ThreadPool(int threads) : threads_(std::max(1, threads)) {
  for (int i = 1; i < threads_; ++i) workers_.emplace_back([this, i] { worker(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : workers_) t.join();
}

int ThreadPool::default_threads() {
  unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(std::min(n, 16u));
}

void ThreadPool::worker(int) {
  unsigned long seen = 0;
  for (;;) {
    const std::function<void(int)>* job;
    int part;
    {
      std::unique_lock<std::mutex> lock(mu_);
      start_cv_.wait(lock, [&] { return stop_ || (generation_ != seen && next_part_ < parts_); });
      if (stop_) return;
      part = next_part_++;
      if (next_part_ >= parts_) seen = generation_;
      job = job_;
    }
    (*job)(part);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (--pending_ == 0) done_cv_.notify_all();
    }
  }
}

void ThreadPool::run(int parts, const std::function<void(int)>& fn) {
  if (parts <= 0) return;
  if (threads_ == 1 || parts == 1) {
    for (int p = 0; p < parts; ++p) fn(p);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_ = &fn;
    parts_ = parts;
    next_part_ = 1;  // part 0 is ours
    pending_ = parts - 1;
    ++generation_;
  }
  start_cv_.notify_all();
  fn(0);
  // Help with remaining parts, then wait for the workers.
  for (;;) {
    int part;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (next_part_ >= parts_) break;
      part = next_part_++;
    }
    fn(part);
    std::lock_guard<std::mutex> lock(mu_);
    --pending_;
  }
  std::unique_lock<std::mutex> lock(mu_);
  done_cv_.wait(lock, [&] { return pending_ == 0; });
  job_ = nullptr;
}

void ThreadPool::for_range(int n, const std::function<void(int, int, int)>& fn) {
  const int k = threads_;
  run(k, [&](int p) {
    int b, e;
    split_range(n, k, p, b, e);
    if (b < e) fn(p, b, e);
  });
}

}  // namespace nnfc::learn
