// A tiny fixed-size pool for data-parallel loops. Work is split into a fixed number of parts that does
// not depend on timing, and callers reduce per-part results in part order, so results are bit-identical
// run to run for a given seed.
#pragma once
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace nnfc::learn {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return threads_; }
  // Runs fn(part) for part in [0, parts); the calling thread takes part 0 and blocks until all finish.
  void run(int parts, const std::function<void(int)>& fn);
  // Splits [0, n) into size() contiguous ranges (fixed boundaries) and runs fn(part, begin, end).
  void for_range(int n, const std::function<void(int, int, int)>& fn);

  static int default_threads();

 private:
  void worker(int index);
  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int)>* job_ = nullptr;
  int parts_ = 0, next_part_ = 0, pending_ = 0;
  unsigned long generation_ = 0;
  bool stop_ = false;
};

// Contiguous range of part p when n items are split into k parts.
inline void split_range(int n, int k, int p, int& begin, int& end) {
  begin = static_cast<int>(static_cast<long long>(n) * p / k);
  end = static_cast<int>(static_cast<long long>(n) * (p + 1) / k);
}

}  // namespace nnfc::learn
