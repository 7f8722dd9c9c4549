#pragma once
/// A disjoint-set forest that many threads may update at once (lock-free: compare-and-swap
/// linking and path halving, after Anderson and Woll, "Wait-free parallel algorithms for the
/// union-find problem", STOC 1991). The sets it ends with depend only on the unions asked for,
/// never on their order or on the thread count, which is what makes the clusterings built on it
/// deterministic.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>

namespace lidarclust {

/// Disjoint sets over the elements 0..n-1. Find, Unite and Same are safe to call concurrently;
/// a root is always the smallest element of its set (links go from the larger root to the
/// smaller), so Find gives a canonical representative once all unions are done.
class ConcurrentUnionFind {
 public:
  /// n singleton sets {0}, {1}, ..., {n-1}.
  explicit ConcurrentUnionFind(std::size_t n)
      : parent_(std::make_unique<std::atomic<std::uint32_t>[]>(n)), size_(n) {
    for (std::size_t i = 0; i < n; ++i) {
      parent_[i].store(static_cast<std::uint32_t>(i), std::memory_order_relaxed);
    }
  }

  /// Number of elements.
  [[nodiscard]] std::size_t size() const { return size_; }

  /// The root of x's set (halving the path on the way: each visited node is pointed at its
  /// grandparent; a lost race only means less halving).
  [[nodiscard]] std::uint32_t Find(std::uint32_t x) const {
    std::uint32_t parent = parent_[x].load(std::memory_order_relaxed);
    while (parent != x) {
      const std::uint32_t grandparent = parent_[parent].load(std::memory_order_relaxed);
      // A plain store, not a compare-and-swap: x is not a root, so only halving ever moves its
      // parent, always to an ancestor (links only join trees); a store racing another halving
      // may point x lower than the other did, but still at an ancestor, so the sets and roots
      // are the same (and a locked instruction per step is avoided).
      if (grandparent != parent) parent_[x].store(grandparent, std::memory_order_relaxed);
      x = parent;
      parent = parent_[x].load(std::memory_order_relaxed);
    }
    return x;
  }

  /// True when a and b are known to be in one set. Under concurrent unions a false answer may be
  /// stale (they may just have been joined); a true answer never is.
  [[nodiscard]] bool Same(std::uint32_t a, std::uint32_t b) const { return Find(a) == Find(b); }

  /// Joins the sets of a and b. Returns true when they were separate.
  bool Unite(std::uint32_t a, std::uint32_t b) {
    while (true) {
      a = Find(a);
      b = Find(b);
      if (a == b) return false;
      if (a < b) std::swap(a, b);
      // Link the larger root a below the smaller root b, only if a is still a root.
      std::uint32_t expected = a;
      if (parent_[a].compare_exchange_strong(expected, b, std::memory_order_relaxed)) return true;
    }
  }

  /// Unite for a forest no other thread uses meanwhile: the same sets and roots, the link a
  /// plain store instead of a locked compare-and-swap (a few times the cost of the store).
  bool UniteUnshared(std::uint32_t a, std::uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return false;
    if (a < b) std::swap(a, b);
    parent_[a].store(b, std::memory_order_relaxed);
    return true;
  }

 private:
  // mutable: Find halves paths, which changes no set.
  mutable std::unique_ptr<std::atomic<std::uint32_t>[]> parent_;
  std::size_t size_ = 0;
};

}  // namespace lidarclust
