#include "lidarclust/core/parallel.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#if LIDARCLUST_PARALLEL_STD
#include <atomic>
#include <exception>
#include <map>
#include <mutex>
#include <vector>
#else
#include <tbb/info.h>
#endif

namespace lidarclust::parallel {
namespace {

int CheckedThreads(int threads, const char* what) {
  if (threads < 0) {
    throw std::invalid_argument(std::string(what) + ": thread count " + std::to_string(threads) +
                                " is negative");
  }
  return threads;
}

}  // namespace

#if LIDARCLUST_PARALLEL_STD

namespace {

// Chunks per thread for Chunking::kAuto: enough for threads that finish early to take more.
constexpr std::size_t kChunksPerThread = 8;

// The active ThreadLimits (count of each value) and their smallest value (0: none).
std::mutex limits_mutex;
std::map<int, int> active_limits;
std::atomic<int> smallest_limit{0};

void UpdateSmallestLimit() {  // limits_mutex held
  smallest_limit.store(active_limits.empty() ? 0 : active_limits.begin()->first,
                       std::memory_order_relaxed);
}

thread_local int scoped_threads = 0;     // the innermost WithThreads of this thread, 0: none
thread_local bool inside_chunk = false;  // this thread is running a chunk of a ParallelFor

}  // namespace

int DefaultThreads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

int MaxThreads() {
  if (inside_chunk) return 1;
  const int limit = smallest_limit.load(std::memory_order_relaxed);
  if (scoped_threads > 0) return limit > 0 ? std::min(scoped_threads, limit) : scoped_threads;
  return limit > 0 ? limit : DefaultThreads();
}

ThreadLimit::ThreadLimit(int threads) : threads_(CheckedThreads(threads, "ThreadLimit")) {
  if (threads_ == 0) return;
  const std::lock_guard lock(limits_mutex);
  ++active_limits[threads_];
  UpdateSmallestLimit();
}

ThreadLimit::~ThreadLimit() {
  if (threads_ == 0) return;
  const std::lock_guard lock(limits_mutex);
  const auto it = active_limits.find(threads_);
  if (--it->second == 0) active_limits.erase(it);
  UpdateSmallestLimit();
}

namespace detail {

ScopedThreads::ScopedThreads(int threads) : previous_(scoped_threads) {
  scoped_threads = CheckedThreads(threads, "WithThreads");
}

ScopedThreads::~ScopedThreads() { scoped_threads = previous_; }

void RunChunks(std::size_t begin, std::size_t end, std::size_t grain, Chunking chunking,
               ChunkFunction run, const void* body) {
  if (grain == 0) throw std::invalid_argument("ParallelFor: grain 0");
  const std::size_t n = end - begin;
  const auto allowed = static_cast<std::size_t>(MaxThreads());
  std::size_t chunk = grain;
  if (chunking == Chunking::kAuto) {
    const std::size_t wanted_chunks = allowed * kChunksPerThread;
    chunk = std::max(grain, n / wanted_chunks + (n % wanted_chunks != 0 ? 1 : 0));
  }
  const std::size_t chunks = n / chunk + (n % chunk != 0 ? 1 : 0);
  const std::size_t threads = std::min(allowed, chunks);
  if (threads <= 1) {
    // Serially on the calling thread; a loop nested in the body may still go parallel.
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t lo = begin + c * chunk;
      run(body, lo, c + 1 == chunks ? end : lo + chunk);
    }
    return;
  }

  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  const auto work = [&]() noexcept {
    const bool was_inside = inside_chunk;
    inside_chunk = true;  // loops nested in the body run serially: at most `threads` threads
    while (!failed.load(std::memory_order_relaxed)) {
      const std::size_t c = next.fetch_add(1, std::memory_order_relaxed);
      if (c >= chunks) break;
      const std::size_t lo = begin + c * chunk;
      try {
        run(body, lo, c + 1 == chunks ? end : lo + chunk);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
      }
    }
    inside_chunk = was_inside;
  };
  std::vector<std::thread> helpers;
  try {
    helpers.reserve(threads - 1);
    for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(work);
  } catch (const std::exception&) {
    // No more threads to be had (std::system_error): the ones started and this one do all the
    // chunks, so the loop still completes.
  }
  work();
  for (std::thread& helper : helpers) helper.join();  // join: every chunk's writes are visible
  if (error) std::rethrow_exception(error);
}

}  // namespace detail

#else  // the tbb backend

int DefaultThreads() { return tbb::info::default_concurrency(); }

int MaxThreads() {
  const auto limit =
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  const auto clamped =
      static_cast<int>(std::min<std::size_t>(limit, std::numeric_limits<int>::max()));
  return std::min(tbb::this_task_arena::max_concurrency(), clamped);
}

ThreadLimit::ThreadLimit(int threads) {
  if (CheckedThreads(threads, "ThreadLimit") > 0) {
    control_.emplace(tbb::global_control::max_allowed_parallelism,
                     static_cast<std::size_t>(threads));
  }
}

ThreadLimit::~ThreadLimit() = default;

#endif

}  // namespace lidarclust::parallel
