#include "lidarclust/core/kmeans_assign.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "lidarclust/core/parallel.hpp"

namespace lidarclust::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A bound only decides when it wins by this relative margin, so the rounding in the bound
// updates can never keep a label that the exact comparison would change (near-ties go to a
// search, which breaks them towards the lowest index as scikit-learn does).
constexpr double kKeep = 1.0 - 1e-10;

// One formula for every squared distance, so that ties compare equal whichever path found them.
double SquaredDistance(const CenterTable& t, std::size_t j, const Eigen::Vector3d& p) {
  const double dx = t.x[j] - p.x();
  const double dy = t.y[j] - p.y();
  const double dz = t.z[j] - p.z();
  return dx * dx + dy * dy + dz * dz;
}

// The two smallest squared distances offered, with the lowest index at the smallest whatever
// the order of the offers.
struct TwoNearest {
  double best = kInf, second = kInf;
  std::size_t best_j = 0;
  void Offer(double d2, std::size_t j) {
    if (d2 < best || (d2 == best && j < best_j)) {
      second = best;
      best = d2;
      best_j = j;
    } else if (d2 < second) {
      second = d2;
    }
  }
};

void Store(const TwoNearest& n, std::size_t i, Assignment& out) {
  out.labels[i] = static_cast<std::int32_t>(n.best_j);
  out.upper[i] = std::sqrt(n.best);
  out.lower[i] = std::sqrt(n.second);
}

// The nearest centres by visiting all of them.
void SearchAll(const CenterTable& t, const Eigen::Vector3d& p, std::size_t i, Assignment& out) {
  TwoNearest n;
  for (std::size_t j = 0; j < t.size(); ++j) n.Offer(SquaredDistance(t, j, p), j);
  Store(n, i, out);
}

// The nearest centres by visiting the centres in order of distance from centre g, at
// d2_g = d(p, c_g)^2 from the point, after Newling & Fleuret's Exponion (ICML 2016): a centre j
// is at least d(c_g, c_j) - u from the point (u = d(p, c_g)), so the visit stops once that
// exceeds the second smallest distance found.
void SearchFrom(const CenterTable& t, const Eigen::Vector3d& p, std::size_t g, double d2_g,
                std::size_t i, Assignment& out) {
  const double u = std::sqrt(d2_g);
  const CenterTable::Neighbour* list = t.neighbours.data() + g * t.size();
  TwoNearest n;
  double stop2 = kInf;
  for (std::size_t r = 0; r < t.head; ++r) {
    if (list[r].gap2 > stop2) {
      Store(n, i, out);
      return;
    }
    const std::uint32_t j = list[r].j;
    const double second = n.second;
    n.Offer(j == g ? d2_g : SquaredDistance(t, j, p), j);
    if (n.second != second) {
      const double stop = (u + std::sqrt(n.second)) / kKeep;
      stop2 = stop * stop;
    }
  }
  if (t.head == t.size() && t.head > 0) {
    Store(n, i, out);
  } else {
    SearchAll(t, p, i, out);  // no list, or its sorted head ran out before the search stopped
  }
}

// A later step for one point: move the bounds by the shifts, then prove the label with the
// bounds, else with the exact own distance, else search.
void Check(const CenterTable& t, const CenterShifts& shifts, const Eigen::Vector3d& p,
           std::size_t i, Assignment& s) {
  const auto a = static_cast<std::size_t>(s.labels[i]);
  // A centre j beyond a's local neighbours was at least local_reach - upper from the point and
  // moved at most top[0]: when that stays above lower - local_max, only the local moves count.
  const double far_lower = shifts.local_reach[a] - s.upper[i] - shifts.top[0];
  const double local_lower = s.lower[i] - shifts.local_max[a];
  const double global_lower = s.lower[i] - (a == shifts.top_j ? shifts.top[1] : shifts.top[0]);
  const double lower = s.lower[i] = far_lower >= local_lower ? local_lower : global_lower;
  const double upper = s.upper[i] += shifts.shift[a];
  const double limit = std::max(t.half_gap[a], lower) * kKeep;
  if (upper < limit) return;
  const double d2_a = SquaredDistance(t, a, p);
  s.upper[i] = std::sqrt(d2_a);
  if (s.upper[i] < limit) return;
  SearchFrom(t, p, a, d2_a, i, s);
}

}  // namespace

Chunks::Chunks(std::size_t n) {
  constexpr std::size_t kMinSize = 4096;
  constexpr std::size_t kMaxCount = 64;
  size = std::max(kMinSize, (n + kMaxCount - 1) / kMaxCount);
  count = (n + size - 1) / size;
}

void CenterTable::Update(const std::vector<Eigen::Vector3d>& centers) {
  const std::size_t k = centers.size();
  const bool first = x.size() != k;
  x.resize(k);
  y.resize(k);
  z.resize(k);
  for (std::size_t j = 0; j < k; ++j) {
    x[j] = centers[j].x();
    y[j] = centers[j].y();
    z[j] = centers[j].z();
  }
  half_gap.assign(k, kInf);
  if (k > kMaxNeighbourTable) {
    head = 0;
    for (std::size_t a = 0; a < k; ++a) {
      for (std::size_t b = a + 1; b < k; ++b) {
        const double half = 0.5 * std::sqrt(SquaredDistance(*this, b, centers[a]));
        half_gap[a] = std::min(half_gap[a], half);
        half_gap[b] = std::min(half_gap[b], half);
      }
    }
    return;
  }
  head = std::min(k, kHeadSize);
  neighbours.resize(k * k);
  // (distance, index) is a total order, so each head is unique: the same for any thread count
  // and whatever order the list had before.
  const auto nearer = [](const Neighbour& l, const Neighbour& r) {
    return l.gap2 < r.gap2 || (l.gap2 == r.gap2 && l.j < r.j);
  };
  const auto insert_in_head = [&](Neighbour* list, std::size_t r) {
    const Neighbour value = list[r];
    for (; r > 0 && nearer(value, list[r - 1]); --r) list[r] = list[r - 1];
    list[r] = value;
  };
  parallel::ParallelFor(0, k, 1, [&](std::size_t rows_begin, std::size_t rows_end) {
    std::vector<double> row(k);
    for (std::size_t a = rows_begin; a != rows_end; ++a) {
      for (std::size_t b = 0; b < k; ++b) row[b] = SquaredDistance(*this, b, centers[a]);
      Neighbour* list = neighbours.data() + a * k;
      for (std::size_t r = 0; r < k; ++r) {
        if (first) list[r].j = static_cast<std::uint32_t>(r);
        list[r].gap2 = row[list[r].j];
      }
      if (first) {
        std::partial_sort(list, list + head, list + k, nearer);
      } else {
        for (std::size_t r = 1; r < head; ++r) insert_in_head(list, r);
        // A tail entry nearer than the last of the head swaps in, and is sorted into place.
        for (std::size_t r = head; r < k; ++r) {
          if (nearer(list[r], list[head - 1])) {
            std::swap(list[r], list[head - 1]);
            insert_in_head(list, head - 1);
          }
        }
      }
      if (k > 1) half_gap[a] = 0.5 * std::sqrt((list[0].j == a ? list[1] : list[0]).gap2);
    }
  });
}

void CenterShifts::Measure(const std::vector<Eigen::Vector3d>& old_centers,
                           const std::vector<Eigen::Vector3d>& new_centers,
                           const CenterTable& old_table) {
  const std::size_t k = old_centers.size();
  shift.resize(k);
  top[0] = top[1] = 0.0;
  top_j = 0;
  for (std::size_t j = 0; j < k; ++j) {
    const double d = shift[j] = (new_centers[j] - old_centers[j]).norm();
    if (d > top[0]) {
      top[1] = top[0];
      top[0] = d;
      top_j = j;
    } else if (d > top[1]) {
      top[1] = d;
    }
  }
  local_max.assign(k, top[0]);
  local_reach.assign(k, kInf);
  const std::size_t size = old_table.head;
  for (std::size_t a = 0; a < k; ++a) {
    const CenterTable::Neighbour* list = old_table.neighbours.data() + a * k;
    double max = 0.0;
    std::size_t taken = 0, r = 0;
    for (; r < size && taken < kLocal; ++r) {
      if (list[r].j == a) continue;
      max = std::max(max, shift[list[r].j]);
      ++taken;
    }
    if (r < size && list[r].j == a) ++r;
    if (r < size) {
      local_max[a] = max;
      local_reach[a] = std::sqrt(list[r].gap2);
    } else if (size == k) {
      local_max[a] = max;  // every other centre is local
    }
  }
}

double CenterShifts::TotalSquared() const {
  double total = 0.0;
  for (const double s : shift) total += s * s;
  return total;
}

Assignment::Assignment(std::size_t n) : labels(n, -1), upper(n, kInf), lower(n, 0.0) {}

ChunkSums::ChunkSums(std::size_t num_chunks, std::size_t num_centers)
    : k(num_centers), sums(num_chunks * num_centers * 3), counts(num_chunks * num_centers) {}

std::size_t AssignStep(const std::vector<Eigen::Vector3d>& points, const CenterTable& table,
                       const CenterShifts* shifts, Assignment& state, ChunkSums* sums) {
  const Chunks chunks(points.size());
  const std::size_t k = table.size();
  std::vector<std::size_t> changed(chunks.count, 0);
  parallel::ParallelFor(
      0, chunks.count, 1,
      [&](std::size_t chunks_begin, std::size_t chunks_end) {
        for (std::size_t c = chunks_begin; c != chunks_end; ++c) {
          double* chunk_sums = sums != nullptr ? sums->sums.data() + c * k * 3 : nullptr;
          std::int64_t* chunk_counts = sums != nullptr ? sums->counts.data() + c * k : nullptr;
          if (sums != nullptr) {
            std::fill(chunk_sums, chunk_sums + k * 3, 0.0);
            std::fill(chunk_counts, chunk_counts + k, 0);
          }
          const std::size_t begin = c * chunks.size;
          const std::size_t end = std::min(points.size(), begin + chunks.size);
          for (std::size_t i = begin; i < end; ++i) {
            const Eigen::Vector3d& p = points[i];
            const std::int32_t before = state.labels[i];
            if (shifts != nullptr) {
              Check(table, *shifts, p, i, state);
            } else if (i == begin) {
              SearchAll(table, p, i, state);
            } else {
              // Consecutive scan points are usually neighbours: the previous point's centre is
              // a good place to start the search.
              const auto g = static_cast<std::size_t>(state.labels[i - 1]);
              SearchFrom(table, p, g, SquaredDistance(table, g, p), i, state);
            }
            const auto label = static_cast<std::size_t>(state.labels[i]);
            changed[c] += state.labels[i] != before ? 1 : 0;
            if (sums != nullptr) {
              chunk_sums[label * 3 + 0] += p.x();
              chunk_sums[label * 3 + 1] += p.y();
              chunk_sums[label * 3 + 2] += p.z();
              ++chunk_counts[label];
            }
          }
        }
      },
      parallel::Chunking::kSimple);
  return std::accumulate(changed.begin(), changed.end(), std::size_t{0});
}

}  // namespace lidarclust::detail
