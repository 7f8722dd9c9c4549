#include "lidarclust/core/oriented_box.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace lidarclust {
namespace {

constexpr double kPi = std::numbers::pi;

// |a - b| for directions of a line (modulo pi), radians.
double LineAngleDiff(double a, double b) {
  double d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

// The footprint corners' frame: does the box hold the point (with a tolerance, metres)?
bool Contains(const OrientedBox& box, const Point3f& p, double tol) {
  const double c = std::cos(box.yaw_rad);
  const double s = std::sin(box.yaw_rad);
  const double dx = p.x() - box.center_m.x();
  const double dy = p.y() - box.center_m.y();
  const double u = c * dx + s * dy;
  const double v = -s * dx + c * dy;
  return std::abs(u) <= box.size_m.x() / 2 + tol && std::abs(v) <= box.size_m.y() / 2 + tol &&
         std::abs(p.z() - box.center_m.z()) <= box.size_m.z() / 2 + tol;
}

// Points on and in a rotated box: its 8 corners, its outline and its inside.
std::vector<Point3f> BoxPoints(const Point3f& center, const Point3f& size, double yaw,
                               std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  std::vector<Point3f> points;
  auto add = [&](double u, double v, double w) {
    const double x = center.x() + u * size.x() * std::cos(yaw) - v * size.y() * std::sin(yaw);
    const double y = center.y() + u * size.x() * std::sin(yaw) + v * size.y() * std::cos(yaw);
    points.emplace_back(static_cast<float>(x), static_cast<float>(y),
                        static_cast<float>(center.z() + w * size.z()));
  };
  for (const double u : {-0.5, 0.5}) {
    for (const double v : {-0.5, 0.5}) {
      for (const double w : {-0.5, 0.5}) add(u, v, w);
    }
  }
  for (int i = 0; i < 200; ++i) {
    const double t = unit(rng);
    const double side = i % 4;
    if (side == 0) add(t, -0.5, unit(rng));
    if (side == 1) add(t, 0.5, unit(rng));
    if (side == 2) add(-0.5, t, unit(rng));
    if (side == 3) add(0.5, t, unit(rng));
    add(unit(rng), unit(rng), unit(rng));
  }
  return points;
}

TEST(FitOrientedBox, RecoversRotatedBoxes) {
  const std::vector<Point3f> sizes = {{4.5F, 1.8F, 1.5F}, {0.6F, 0.5F, 1.7F}, {12.0F, 2.5F, 3.5F}};
  for (const Point3f& size : sizes) {
    for (const double yaw_deg : {-89.0, -80.0, -45.0, -10.0, 0.0, 10.0, 30.0, 60.0, 89.0, 135.0}) {
      const double yaw = yaw_deg * kPi / 180.0;
      const Point3f center(15.0F, -7.0F, -0.9F);
      const std::vector<Point3f> points = BoxPoints(center, size, yaw, 7);
      const OrientedBox box = FitOrientedBox(points);
      SCOPED_TRACE(testing::Message() << "size " << size.transpose() << " yaw " << yaw_deg);
      EXPECT_LT(LineAngleDiff(box.yaw_rad, yaw), 0.1 * kPi / 180.0);
      EXPECT_GE(box.yaw_rad, -kPi / 2 - 1e-6);
      EXPECT_LT(box.yaw_rad, kPi / 2 + 1e-6);
      EXPECT_NEAR(box.size_m.x(), size.x(), 0.01F);
      EXPECT_NEAR(box.size_m.y(), size.y(), 0.01F);
      EXPECT_NEAR(box.size_m.z(), size.z(), 0.01F);
      EXPECT_LE((box.center_m - center).norm(), 0.01F);
      for (const Point3f& p : points) ASSERT_TRUE(Contains(box, p, 1e-4));
    }
  }
}

// The exact minimum-area footprint: the best rectangle aligned with the direction of some pair
// of points (the minimum has a side on a hull edge, whose direction is such a pair).
double BruteForceMinArea(const std::vector<Point3f>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      const Eigen::Vector2d e = (points[j] - points[i]).head<2>().cast<double>();
      if (e.norm() == 0.0) continue;
      const Eigen::Vector2d u = e.normalized();
      const Eigen::Vector2d v(-u.y(), u.x());
      double u_lo = std::numeric_limits<double>::infinity();
      double u_hi = -u_lo;
      double v_lo = u_lo;
      double v_hi = -u_lo;
      for (const Point3f& p : points) {
        const Eigen::Vector2d q = p.head<2>().cast<double>();
        u_lo = std::min(u_lo, u.dot(q));
        u_hi = std::max(u_hi, u.dot(q));
        v_lo = std::min(v_lo, v.dot(q));
        v_hi = std::max(v_hi, v.dot(q));
      }
      best = std::min(best, (u_hi - u_lo) * (v_hi - v_lo));
    }
  }
  return best;
}

TEST(FitOrientedBox, MinimumAreaMatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::normal_distribution<float> noise(0.0F, 1.0F);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Point3f> points;
    const int n = 3 + trial * 2;
    const float sx = 0.2F + static_cast<float>(trial % 5);
    for (int i = 0; i < n; ++i) {
      // Anisotropic blobs and L shapes (two walls of a car seen from a corner).
      if (trial % 2 == 0) {
        points.emplace_back(sx * noise(rng), noise(rng), noise(rng));
      } else {
        const float t = std::abs(noise(rng));
        points.push_back(i % 2 == 0 ? Point3f(t * sx, 0.02F * noise(rng), 0)
                                    : Point3f(0.02F * noise(rng), t, 1));
      }
    }
    const OrientedBox box = FitOrientedBox(points);
    const double area = static_cast<double>(box.size_m.x()) * box.size_m.y();
    const double expected = BruteForceMinArea(points);
    EXPECT_NEAR(area, expected, 1e-4 * expected + 1e-9) << "trial " << trial;
    EXPECT_GE(box.size_m.x(), box.size_m.y());
    for (const Point3f& p : points) ASSERT_TRUE(Contains(box, p, 1e-4)) << "trial " << trial;
  }
}

TEST(FitOrientedBox, DegenerateInputs) {
  EXPECT_THROW((void)FitOrientedBox({}), std::invalid_argument);
  EXPECT_THROW((void)FitOrientedBox({{0, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}}),
               std::invalid_argument);
  const OrientedBox one = FitOrientedBox({{1, 2, 3}});
  EXPECT_EQ(one.center_m, Point3f(1, 2, 3));
  EXPECT_EQ(one.size_m, Point3f::Zero());
  EXPECT_EQ(one.yaw_rad, 0.0F);
  const OrientedBox same = FitOrientedBox({{1, 2, 3}, {1, 2, 3}, {1, 2, 5}});
  EXPECT_NEAR((same.center_m - Point3f(1, 2, 4)).norm(), 0.0F, 1e-6F);
  EXPECT_NEAR(same.size_m.z(), 2.0F, 1e-6F);
  // Collinear footprints: a box of width 0 along the line, whatever the point order.
  const OrientedBox line = FitOrientedBox({{2, 2, 0}, {0, 0, 0}, {1, 1, 1}, {3, 3, 0.5F}});
  EXPECT_NEAR(line.size_m.x(), 3.0F * std::sqrt(2.0F), 1e-5F);
  EXPECT_NEAR(line.size_m.y(), 0.0F, 1e-6F);
  EXPECT_NEAR(line.yaw_rad, kPi / 4, 1e-6);
  EXPECT_NEAR((line.center_m - Point3f(1.5F, 1.5F, 0.5F)).norm(), 0.0F, 1e-5F);
  const OrientedBox steep = FitOrientedBox({{0, 0, 0}, {-1, 2, 0}});
  EXPECT_NEAR(steep.yaw_rad, std::atan2(2.0, -1.0) - kPi, 1e-6);
  // A square: the sides are equal; the yaw is one of the two side directions.
  const OrientedBox square = FitOrientedBox({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  EXPECT_NEAR(square.size_m.x(), 1.0F, 1e-6F);
  EXPECT_NEAR(square.size_m.y(), 1.0F, 1e-6F);
  EXPECT_LT(std::fmod(std::abs(square.yaw_rad), kPi / 2), 1e-6);
}

using Vec2 = Eigen::Vector2d;

double Cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// The hull by brute force: a -> b is a counter-clockwise edge when every point is strictly left
// of it or on the closed segment [a, b]; the vertices are followed along these edges from the
// lowest (x, y). Exact when the crosses are (small integer coordinates).
std::vector<Vec2> BruteForceHull(const std::vector<Point3f>& points, const Vec2& mean) {
  std::vector<Vec2> distinct;
  distinct.reserve(points.size());
  for (const Point3f& p : points) distinct.push_back(p.head<2>().cast<double>() - mean);
  std::sort(distinct.begin(), distinct.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() == 1) return distinct;
  auto on_segment = [](const Vec2& a, const Vec2& b, const Vec2& p) {
    return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
  };
  const std::size_t n = distinct.size();
  std::vector<std::size_t> next(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const bool edge = std::all_of(distinct.begin(), distinct.end(), [&](const Vec2& p) {
        const double c = Cross2(distinct[i], distinct[j], p);
        return c > 0.0 || (c == 0.0 && on_segment(distinct[i], distinct[j], p));
      });
      if (edge) {
        EXPECT_EQ(next[i], n) << "two edges leave vertex " << i;
        next[i] = j;
      }
    }
  }
  std::vector<Vec2> hull;
  std::size_t v = 0;
  do {
    hull.push_back(distinct[v]);
    v = next[v];
  } while (v != 0 && v != n && hull.size() <= n);
  EXPECT_NE(v, n) << "the brute-force hull is not a cycle";
  return hull;
}

void ExpectHull(const std::vector<Point3f>& points, const Vec2& mean, const std::string& what) {
  const std::vector<Vec2> hull = detail::FootprintHull(points, mean);
  const std::vector<Vec2> expected = BruteForceHull(points, mean);
  ASSERT_EQ(hull.size(), expected.size()) << what;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    ASSERT_EQ(hull[i], expected[i]) << what << " vertex " << i;
  }
}

TEST(FootprintHull, MatchesBruteForceOnIntegerPoints) {
  // Small integer coordinates: exact crosses, many duplicates and collinear points.
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 60;
    const int range = 1 + trial % 7;
    std::uniform_int_distribution<int> coord(-range, range);
    std::vector<Point3f> points;
    for (int i = 0; i < n; ++i) {
      const auto t = static_cast<float>(coord(rng));
      if (trial % 5 == 1) {
        points.emplace_back(t, 2 * t - 1, 0.0F);  // one line
      } else if (trial % 5 == 2) {
        points.emplace_back(3.0F, t, 0.0F);  // a vertical line
      } else {
        points.emplace_back(t, static_cast<float>(coord(rng)), static_cast<float>(i));
      }
    }
    ExpectHull(points, Vec2::Zero(), "trial " + std::to_string(trial));
  }
}

TEST(FootprintHull, MatchesBruteForceOnRandomPoints) {
  std::mt19937_64 rng(9);
  std::normal_distribution<float> noise(0.0F, 1.0F);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Point3f> points;
    const int n = 5 + trial * 3;
    points.reserve(static_cast<std::size_t>(n));
    const Point3f offset(20.0F * noise(rng), 20.0F * noise(rng), 0.0F);
    for (int i = 0; i < n; ++i) {
      points.push_back(offset + Point3f((1 + trial % 4) * noise(rng), noise(rng), 0.0F));
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Point3f& p : points) mean += p.cast<double>();
    mean /= static_cast<double>(points.size());
    ExpectHull(points, mean.head<2>(), "trial " + std::to_string(trial));
  }
}

TEST(FootprintHull, MatchesBruteForceOnLargeInputs) {
  // Enough points for the octagon filter and the radix sort (64 keys or more) to run.
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> coord(-1000, 1000);
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<Point3f> points;
    for (int i = 0; i < 300; ++i) {
      const auto x = static_cast<float>(coord(rng));
      // Blobs, a thin wall and an L shape (the clusters of a scan).
      const auto y = trial == 0   ? static_cast<float>(coord(rng))
                     : trial == 1 ? x / 8 + static_cast<float>(coord(rng) % 3)
                                  : (i % 2 == 0 ? static_cast<float>(coord(rng) % 4) : x);
      points.emplace_back(trial == 3 && i % 2 == 0 ? std::abs(x) : x, y, 0.0F);
    }
    ExpectHull(points, Vec2::Zero(), "trial " + std::to_string(trial));
  }
  std::vector<Point3f> circle;  // every point a vertex
  for (int i = 0; i < 200; ++i) {
    const double a = 2 * kPi * i / 200;
    circle.emplace_back(static_cast<float>(10 * std::cos(a)), static_cast<float>(10 * std::sin(a)),
                        0.0F);
  }
  const std::vector<Vec2> hull = detail::FootprintHull(circle, Vec2::Zero());
  EXPECT_EQ(hull.size(), circle.size());
  ExpectHull(circle, Vec2::Zero(), "circle");
}

TEST(FootprintHull, DegenerateInputs) {
  ExpectHull({{1, 2, 0}}, Vec2::Zero(), "one point");
  ExpectHull({{1, 2, 0}, {1, 2, 5}, {1, 2, 1}}, Vec2::Zero(), "one point thrice");
  ExpectHull({{1, 2, 0}, {-1, 2, 0}}, Vec2::Zero(), "two points");
  ExpectHull({{0, 0, 0}, {-0.0F, 1, 0}, {0, -0.0F, 0}, {-0.0F, -0.0F, 0}, {1, 1, 0}}, Vec2::Zero(),
             "signed zeros");
  std::vector<Point3f> line;
  line.reserve(20);
  for (int i = 0; i < 20; ++i) line.emplace_back(static_cast<float>(i % 7), 0.0F, 0.0F);
  ExpectHull(line, Vec2(1, 1), "collinear, repeated");
  std::vector<Point3f> square;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j)
      square.emplace_back(static_cast<float>(i), static_cast<float>(j), 0);
  }
  ExpectHull(square, Vec2(2, 2), "a grid, collinear points on every side");
  // Distinct floats that the centring rounds to the same doubles: tiny x beside a mean of 50,
  // their y decreasing as x increases (the floats' order is not the doubles' order).
  std::vector<Point3f> tiny;
  for (int i = 0; i < 12; ++i) {
    tiny.emplace_back(1e-30F * static_cast<float>(i + 1), static_cast<float>(12 - i), 0.0F);
    tiny.emplace_back(static_cast<float>(i % 3), static_cast<float>(i), 0.0F);
  }
  ExpectHull(tiny, Vec2(50, 0), "ties made by the centring");
}

TEST(FitOrientedBox, FarFromTheOrigin) {
  const Point3f center(80000.0F, -60000.0F, 12.0F);
  const std::vector<Point3f> points = BoxPoints(center, {4.0F, 2.0F, 1.5F}, 0.3, 5);
  const OrientedBox box = FitOrientedBox(points);
  EXPECT_LT(LineAngleDiff(box.yaw_rad, 0.3), 0.5 * kPi / 180.0);
  EXPECT_NEAR(box.size_m.x(), 4.0F, 0.02F);
  EXPECT_NEAR(box.size_m.y(), 2.0F, 0.02F);
}

}  // namespace
}  // namespace lidarclust
