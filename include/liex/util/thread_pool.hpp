// A small fixed-size thread pool with a blocking, chunked parallel_for.
//
// Work is split into index ranges; which thread runs which range never affects results when the
// body writes only to its own indices, so callers get thread-count-independent output as long as
// they reduce per-index results in index order.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace liex {

class ThreadPool {
 public:
  /// The number of threads a pool of `threads` has: ≤ 0 means std::thread::hardware_concurrency().
  static int resolve(int threads) {
    return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
  /// `threads` ≤ 0 means std::thread::hardware_concurrency(). A pool of 1 runs everything inline.
  explicit ThreadPool(int threads = 0) {
    const int n = resolve(threads);
    for (int i = 1; i < n; ++i) workers_.emplace_back([this] { worker_loop(); });
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls body(i) for every i in [begin, end), in chunks of `grain`, on all threads (the caller
  /// included); returns when all are done. The first exception thrown by a body is rethrown.
  template <class Body>
  void parallel_for(std::ptrdiff_t begin, std::ptrdiff_t end, Body&& body, std::ptrdiff_t grain = 1) {
    if (end <= begin) return;
    grain = std::max<std::ptrdiff_t>(1, grain);
    if (workers_.empty() || end - begin <= grain) {
      for (std::ptrdiff_t i = begin; i < end; ++i) body(i);
      return;
    }
    std::lock_guard<std::mutex> serial(submit_mutex_);  // one parallel_for at a time
    std::function<void(std::ptrdiff_t)> fn = [&body](std::ptrdiff_t i) { body(i); };
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &fn;
      next_.store(begin);
      end_ = end;
      grain_ = grain;
      error_ = nullptr;
      active_ = static_cast<int>(workers_.size());
      ++generation_;
    }
    wake_.notify_all();
    run_chunks();
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return active_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void run_chunks() {
    for (;;) {
      const std::ptrdiff_t start = next_.fetch_add(grain_);
      if (start >= end_) return;
      const std::ptrdiff_t stop = std::min(end_, start + grain_);
      try {
        for (std::ptrdiff_t i = start; i < stop; ++i) (*job_)(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
        next_.store(end_);
      }
    }
  }

  void worker_loop() {
    std::size_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      run_chunks();
      std::lock_guard<std::mutex> lock(mutex_);
      if (--active_ == 0) done_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex submit_mutex_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void(std::ptrdiff_t)>* job_ = nullptr;
  std::atomic<std::ptrdiff_t> next_{0};
  std::ptrdiff_t end_ = 0, grain_ = 1;
  std::exception_ptr error_;
  int active_ = 0;
  std::size_t generation_ = 0;
  bool stop_ = false;
};

}  // namespace liex
