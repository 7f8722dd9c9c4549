#pragma once
// The project's parallel layer: every parallel loop and thread limit of lidarclust goes through
// here, never to TBB directly. Two backends, chosen at configure time (-DLIDARCLUST_PARALLEL):
//   tbb (default): forwards to tbb::parallel_for / tbb::global_control / tbb::task_arena, exactly
//        the calls the code made before this layer existed;
//   std: a small fork-join on std::thread (LIDARCLUST_PARALLEL_STD), every synchronisation of
//        which ThreadSanitizer sees (Debian's libtbb is not instrumented, so under TSan the tbb
//        backend reports its task hand-off as races). scripts/sanitize.sh tsan builds it.
// Callers must give results that do not depend on how a range is cut into chunks nor on which
// thread runs a chunk (docs/DESIGN.md, determinism); both backends cut differently.
#include <algorithm>
#include <cstddef>
#include <utility>

#if !LIDARCLUST_PARALLEL_STD
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <optional>
#endif

namespace lidarclust::parallel {

/// How ParallelFor cuts [begin, end) into chunks.
enum class Chunking {
  kAuto,    ///< the backend chooses, from about `grain` indices up (TBB's auto_partitioner)
  kSimple,  ///< chunks of at most `grain` indices (TBB's simple_partitioner; std: exactly
            ///< `grain`, the last one fewer)
};

/// Threads a parallel loop started on the calling thread may use now: the innermost WithThreads
/// of this thread, within the active ThreadLimits (the smallest wins), else DefaultThreads().
/// With the std backend, inside a chunk of a ParallelFor it is 1 (nested loops run serially).
[[nodiscard]] int MaxThreads();

/// Threads used without any limit: one per core.
[[nodiscard]] int DefaultThreads();

/// Process-wide cap on the threads of parallel loops while it lives (tbb::global_control
/// max_allowed_parallelism); 0 leaves the default. Several may live at once: the smallest wins.
/// With the std backend a limit above the cores is still honoured (that many threads run).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;
  ThreadLimit(ThreadLimit&&) = delete;
  ThreadLimit& operator=(ThreadLimit&&) = delete;

 private:
#if LIDARCLUST_PARALLEL_STD
  int threads_;
#else
  std::optional<tbb::global_control> control_;
#endif
};

namespace detail {
// The std backend: runs body(chunk_begin, chunk_end) over [begin, end) on up to MaxThreads()
// threads (the calling thread one of them); rethrows the first exception a chunk threw.
using ChunkFunction = void (*)(const void* body, std::size_t begin, std::size_t end);
void RunChunks(std::size_t begin, std::size_t end, std::size_t grain, Chunking chunking,
               ChunkFunction run, const void* body);

// Sets the calling thread's WithThreads count for its lifetime (std backend).
class ScopedThreads {
 public:
  explicit ScopedThreads(int threads);
  ~ScopedThreads();
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;
  ScopedThreads(ScopedThreads&&) = delete;
  ScopedThreads& operator=(ScopedThreads&&) = delete;

 private:
  int previous_;
};
}  // namespace detail

/// Calls body(chunk_begin, chunk_end) for disjoint chunks covering [begin, end), in parallel.
/// `grain` (at least 1) is the smallest chunk worth a task (see Chunking). An exception thrown
/// by the body reaches the caller once every running chunk has ended (later chunks may not run).
template <class Body>
void ParallelFor(std::size_t begin, std::size_t end, std::size_t grain, const Body& body,
                 Chunking chunking = Chunking::kAuto) {
  if (begin >= end) return;
#if LIDARCLUST_PARALLEL_STD
  detail::RunChunks(
      begin, end, grain, chunking,
      [](const void* b, std::size_t lo, std::size_t hi) { (*static_cast<const Body*>(b))(lo, hi); },
      &body);
#else
  // One thread: the whole range as one chunk, without the task machinery (a scan's pipeline
  // makes hundreds of these loops; callers' results never depend on the chunks).
  if (MaxThreads() <= 1) {
    if (chunking == Chunking::kSimple) {
      for (std::size_t lo = begin; lo < end; lo += std::min(grain, end - lo)) {
        body(lo, lo + std::min(grain, end - lo));
      }
    } else {
      body(begin, end);
    }
    return;
  }
  const auto run = [&](const tbb::blocked_range<std::size_t>& range) {
    body(range.begin(), range.end());
  };
  if (chunking == Chunking::kSimple) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, grain), run,
                      tbb::simple_partitioner());
  } else {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, grain), run);
  }
#endif
}

/// Calls fn(i) for every i in [begin, end), in parallel (tbb::parallel_for(first, last, f)).
template <class Fn>
void ParallelForEach(std::size_t begin, std::size_t end, const Fn& fn) {
#if LIDARCLUST_PARALLEL_STD
  ParallelFor(begin, end, 1, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) fn(i);
  });
#else
  if (begin >= end) return;
  tbb::parallel_for(begin, end, fn);
#endif
}

/// Returns fn(), with the parallel loops it starts on this thread using `threads` threads
/// (within the ThreadLimits; 0: the default). tbb: fn runs in a tbb::task_arena of that size.
template <class Fn>
decltype(auto) WithThreads(int threads, Fn&& fn) {
#if LIDARCLUST_PARALLEL_STD
  const detail::ScopedThreads scope(threads);
  return std::forward<Fn>(fn)();
#else
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  return arena.execute(std::forward<Fn>(fn));
#endif
}

}  // namespace lidarclust::parallel
