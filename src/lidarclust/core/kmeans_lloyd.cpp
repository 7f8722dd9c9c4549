#include "lidarclust/core/kmeans_lloyd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "lidarclust/core/kmeans_assign.hpp"
#include "lidarclust/core/parallel.hpp"

namespace lidarclust::detail {
namespace {

// Sums and counts of the chunks added in chunk order.
void ReduceChunks(const ChunkSums& buffers, std::size_t num_chunks, std::vector<double>& sums,
                  std::vector<std::int64_t>& counts) {
  const std::size_t k = buffers.k;
  std::fill(sums.begin(), sums.end(), 0.0);
  std::fill(counts.begin(), counts.end(), 0);
  for (std::size_t c = 0; c < num_chunks; ++c) {
    for (std::size_t j = 0; j < k; ++j) {
      for (std::size_t axis = 0; axis < 3; ++axis) {
        sums[j * 3 + axis] += buffers.sums[(c * k + j) * 3 + axis];
      }
      counts[j] += buffers.counts[c * k + j];
    }
  }
}

// scikit-learn's _relocate_empty_clusters_dense: the e-th empty cluster (in index order) takes
// the e-th point farthest from the centre of its own label; the point keeps its label until the
// next assignment, but its coordinates move from its cluster's sum to the empty one.
void RelocateEmptyClusters(const std::vector<Eigen::Vector3d>& points,
                           const std::vector<Eigen::Vector3d>& centers, const Labels& labels,
                           std::vector<double>& sums, std::vector<std::int64_t>& counts) {
  std::vector<std::size_t> empty;
  for (std::size_t j = 0; j < counts.size(); ++j) {
    if (counts[j] == 0) empty.push_back(j);
  }
  if (empty.empty()) return;
  std::vector<double> dist2(points.size());
  parallel::ParallelForEach(0, points.size(), [&](std::size_t i) {
    dist2[i] = (points[i] - centers[static_cast<std::size_t>(labels[i])]).squaredNorm();
  });
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0U);
  const auto farther = [&](std::uint32_t a, std::uint32_t b) {
    return dist2[a] > dist2[b] || (dist2[a] == dist2[b] && a < b);
  };
  const auto n_empty = static_cast<std::ptrdiff_t>(empty.size());
  std::partial_sort(order.begin(), order.begin() + n_empty, order.end(), farther);
  for (std::size_t e = 0; e < empty.size(); ++e) {
    const std::uint32_t far = order[e];
    const auto from = static_cast<std::size_t>(labels[far]);
    const std::size_t to = empty[e];
    for (Eigen::Index axis = 0; axis < 3; ++axis) {
      sums[from * 3 + static_cast<std::size_t>(axis)] -= points[far][axis];
      sums[to * 3 + static_cast<std::size_t>(axis)] = points[far][axis];
    }
    --counts[from];
    counts[to] = 1;
  }
}

// M-step as scikit-learn's _average_centers (multiplication by the reciprocal count); a centre
// with no point goes to the data mean.
std::vector<Eigen::Vector3d> NewCenters(const std::vector<double>& sums,
                                        const std::vector<std::int64_t>& counts,
                                        const Eigen::Vector3d& data_mean) {
  std::vector<Eigen::Vector3d> next(counts.size());
  for (std::size_t j = 0; j < counts.size(); ++j) {
    next[j] = counts[j] > 0 ? Eigen::Vector3d(sums[j * 3], sums[j * 3 + 1], sums[j * 3 + 2]) *
                                  (1.0 / static_cast<double>(counts[j]))
                            : data_mean;
  }
  return next;
}

}  // namespace

LloydRun RunLloyd(const std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d> centers,
                  int max_iterations, double tolerance_abs, const Eigen::Vector3d& data_mean) {
  const std::size_t n = points.size();
  const std::size_t k = centers.size();
  const Chunks chunks(n);
  Assignment state(n);
  ChunkSums buffers(chunks.count, k);
  std::vector<double> sums(k * 3);
  std::vector<std::int64_t> counts(k);
  CenterTable table;
  CenterShifts shifts;

  LloydRun run;
  bool strict = false;
  for (int iteration = 0; iteration < max_iterations && !run.converged; ++iteration) {
    run.iterations = iteration + 1;
    table.Update(centers);
    const std::size_t changed =
        AssignStep(points, table, iteration == 0 ? nullptr : &shifts, state, &buffers);
    ReduceChunks(buffers, chunks.count, sums, counts);
    RelocateEmptyClusters(points, centers, state.labels, sums, counts);
    std::vector<Eigen::Vector3d> next = NewCenters(sums, counts, data_mean);
    shifts.Measure(centers, next, table);
    centers = std::move(next);
    if (changed == 0) {
      strict = true;  // labels equal those of the previous iteration: they fit the new centres
      run.converged = true;
      break;
    }
    run.converged = shifts.TotalSquared() <= tolerance_abs;
  }
  if (!strict) {
    // The last E-step, so that the labels are those of the returned centres.
    table.Update(centers);
    (void)AssignStep(points, table, &shifts, state, nullptr);
  }
  run.labels = std::move(state.labels);
  run.centers = std::move(centers);
  return run;
}

double SumSquaredDistances(const std::vector<Eigen::Vector3d>& points, const Labels& labels,
                           const std::vector<Eigen::Vector3d>& centers) {
  const Chunks chunks(points.size());
  std::vector<double> partial(chunks.count, 0.0);
  parallel::ParallelForEach(0, chunks.count, [&](std::size_t c) {
    double sum = 0.0;
    const std::size_t end = std::min(points.size(), (c + 1) * chunks.size);
    for (std::size_t i = c * chunks.size; i < end; ++i) {
      sum += (points[i] - centers[static_cast<std::size_t>(labels[i])]).squaredNorm();
    }
    partial[c] = sum;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

}  // namespace lidarclust::detail
