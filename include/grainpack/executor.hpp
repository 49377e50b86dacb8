// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Who runs the parallel loops. A host code with its own thread pool hands grainpack a
// ParallelFor (as Box2D v3's enqueueTask/finishTask or a Taskflow executor); without one,
// ThreadPool runs them on std::threads. Results never depend on which thread ran which chunk:
// every chunk writes only its own outputs, and sums are taken afterwards in a fixed order.
//
// Why std::threads and not OpenMP: a header-only library cannot rely on the user compiling
// with -fopenmp (the pragmas would silently run serial), and libgomp is not instrumented for
// ThreadSanitizer, whose reports CI treats as failures.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace grainpack {

/// Calls `run_chunk(c)` exactly once for every c in [0, chunk_count), possibly concurrently and
/// in any order, and returns when all calls have returned. `run_chunk` does not throw.
using ParallelFor =
    std::function<void(std::size_t chunk_count, const std::function<void(std::size_t chunk)>& run_chunk)>;

/// The number of threads `requested` stands for: 0 means all hardware threads (at least 1).
inline unsigned resolve_thread_count(unsigned requested) {
  if (requested != 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

/// A fork-join pool of `threads - 1` workers; the calling thread works too. One loop at a time:
/// run() is called from one thread (the owner), as a World steps from one thread. Between loops
/// a worker spins briefly (yielding) before it sleeps: a DEM step runs a few loops a few
/// hundred microseconds apart, and a wake-up from sleep costs tens of microseconds.
class ThreadPool {
 public:
  explicit ThreadPool(unsigned threads) : threads_(std::max(1u, threads)) {
    workers_.reserve(threads_ - 1);
    for (unsigned t = 1; t < threads_; ++t) workers_.emplace_back([this] { work(); });
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool() {
    {
      std::lock_guard lock(mutex_);
      stopping_.store(true, std::memory_order_release);
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }

  unsigned threads() const { return threads_; }

  /// Runs run_chunk(c) for c in [0, chunk_count) on all threads; returns when all are done.
  void run(std::size_t chunk_count, const std::function<void(std::size_t)>& run_chunk) {
    if (chunk_count == 0) return;
    if (threads_ == 1 || chunk_count == 1) {
      for (std::size_t c = 0; c < chunk_count; ++c) run_chunk(c);
      return;
    }
    job_ = &run_chunk;
    chunk_count_ = chunk_count;
    next_.store(0, std::memory_order_relaxed);
    busy_.store(static_cast<unsigned>(workers_.size()), std::memory_order_relaxed);
    {
      std::lock_guard lock(mutex_);  // a worker about to sleep sees the new generation
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    claim_chunks(run_chunk, chunk_count);
    if (!spin_until([&] { return busy_.load(std::memory_order_acquire) == 0; })) {
      std::unique_lock lock(mutex_);
      done_.wait(lock, [&] { return busy_.load(std::memory_order_acquire) == 0; });
    }
  }

  /// This pool as a ParallelFor (the pool must outlive its use).
  ParallelFor as_parallel_for() {
    return [this](std::size_t count, const std::function<void(std::size_t)>& f) { run(count, f); };
  }

 private:
  /// Polls `ready` for a while, pausing then yielding; false if it never became true.
  template <class Ready>
  static bool spin_until(Ready&& ready) {
    for (int round = 0; round < 4096; ++round) {
      if (ready()) return true;
      if (round >= 64) std::this_thread::yield();  // oversubscribed: let the others run
    }
    return ready();
  }

  void claim_chunks(const std::function<void(std::size_t)>& run_chunk, std::size_t count) {
    for (;;) {
      const std::size_t c = next_.fetch_add(1, std::memory_order_relaxed);
      if (c >= count) return;
      run_chunk(c);
    }
  }

  void work() {
    std::size_t seen = 0;
    for (;;) {
      const auto published = [&] {
        return stopping_.load(std::memory_order_acquire) || generation_.load(std::memory_order_acquire) != seen;
      };
      if (!spin_until(published)) {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, published);
      }
      if (stopping_.load(std::memory_order_acquire)) return;
      seen = generation_.load(std::memory_order_acquire);
      claim_chunks(*job_, chunk_count_);
      if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard lock(mutex_);  // the owner may be about to wait
        done_.notify_one();
      }
    }
  }

  unsigned threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  // Written by the owner before the generation is published (release), read after (acquire).
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t chunk_count_ = 0;
  std::atomic<std::size_t> next_{0};
  std::atomic<unsigned> busy_{0};
  std::atomic<std::size_t> generation_{0};
  std::atomic<bool> stopping_{false};
};

namespace detail {

/// The first failure of a parallel loop in the loop's own order: of the exceptions its items
/// threw, rethrow() throws the one with the smallest key (the item's position in the serial
/// loop), so a loop reports the error the serial loop would have stopped at, on any thread count.
class FirstFailure {
 public:
  /// Called in a catch block: keeps the exception in flight if no item with a smaller key has
  /// failed.
  void record(std::size_t key) {
    std::lock_guard lock(mutex_);  // failures are rare: a lock costs nothing in the hot path
    if (!error_ || key < key_) {
      key_ = key;
      error_ = std::current_exception();
    }
  }
  void rethrow() {
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::mutex mutex_;
  std::size_t key_ = 0;
  std::exception_ptr error_;
};

}  // namespace detail

/// What a World or a protocol runs its parallel loops on: a host's ParallelFor if given, else a
/// ThreadPool it creates on first use. Copies share nothing: a copy makes its own pool.
class Executor {
 public:
  Executor() = default;
  Executor(unsigned threads, ParallelFor host) : threads_(resolve_thread_count(threads)), host_(std::move(host)) {}
  Executor(const Executor& other) : threads_(other.threads_), host_(other.host_) {}
  Executor& operator=(const Executor& other) {
    if (this != &other) {
      threads_ = other.threads_;
      host_ = other.host_;
      pool_.reset();
    }
    return *this;
  }
  Executor(Executor&&) noexcept = default;
  Executor& operator=(Executor&&) noexcept = default;

  /// Threads the loops may use (1: everything runs serially on the caller).
  unsigned threads() const { return threads_; }
  bool serial() const { return threads_ == 1 && !host_; }

  /// Runs body(begin, end) over [0, count) in chunks of at least `grain` items. Items are
  /// independent; chunk boundaries do not affect results.
  template <class Body>
  void for_range(std::size_t count, std::size_t grain, Body&& body) {
    if (count == 0) return;
    const std::size_t target = 16 * std::size_t{threads_};  // many per thread: contact costs vary
    const std::size_t size = std::max(grain, (count + target - 1) / target);
    const std::size_t chunks = (count + size - 1) / size;
    if (chunks == 1 || serial()) {
      body(std::size_t{0}, count);
      return;
    }
    const std::function<void(std::size_t)> run = [&](std::size_t c) {
      body(c * size, std::min(count, (c + 1) * size));
    };
    if (host_) {
      host_(chunks, run);
      return;
    }
    if (!pool_) pool_ = std::make_unique<ThreadPool>(threads_);
    pool_->run(chunks, run);
  }

 private:
  unsigned threads_ = 1;
  ParallelFor host_;
  std::unique_ptr<ThreadPool> pool_;
};

}  // namespace grainpack
