#include "lidarclust/core/oriented_box.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace lidarclust {
namespace {

using Vec2 = Eigen::Vector2d;

double Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Akl-Toussaint heuristic: drops the points strictly inside the quadrilateral of the extreme
// points in x and y, which cannot be hull vertices; a dense cluster keeps only a few points for
// the O(m log m) sort of the hull.
void DropInterior(std::vector<Vec2>& points) {
  if (points.size() < 8) return;
  std::array<Vec2, 4> corner{points[0], points[0], points[0],
                             points[0]};  // left, bottom, right, top
  for (const Vec2& p : points) {
    if (p.x() < corner[0].x()) corner[0] = p;
    if (p.y() < corner[1].y()) corner[1] = p;
    if (p.x() > corner[2].x()) corner[2] = p;
    if (p.y() > corner[3].y()) corner[3] = p;
  }
  // Cross(corner[k], corner[k + 1], p) with the edge's differences taken once (the same
  // operations in the same order, so the same values).
  std::array<Vec2, 4> edge;
  for (int k = 0; k < 4; ++k) edge[k] = corner[(k + 1) % 4] - corner[k];
  auto strictly_inside = [&](const Vec2& p) {
    for (int k = 0; k < 4; ++k) {
      const double cross =
          edge[k].x() * (p.y() - corner[k].y()) - edge[k].y() * (p.x() - corner[k].x());
      if (cross <= 0.0) return false;
    }
    return true;
  };
  points.erase(std::remove_if(points.begin(), points.end(), strictly_inside), points.end());
}

// Andrew's monotone chain: the convex hull counter-clockwise, without collinear points, starting
// at the lowest (x, y). Reorders `points`.
std::vector<Vec2> ConvexHull(std::vector<Vec2>& points) {
  DropInterior(points);
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  for (const Vec2& p : points) {  // lower hull
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (auto it = points.rbegin() + 1; it != points.rend(); ++it) {  // upper hull
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], *it) <= 0.0) --k;
    hull[k++] = *it;
  }
  hull.resize(k - 1);  // the last point is the first
  return hull;
}

// A footprint rectangle: axis u (unit), v = u turned +90 degrees, extents along each.
struct Rectangle {
  Vec2 u = Vec2::UnitX();
  double u_min = 0.0;
  double u_max = 0.0;
  double v_min = 0.0;
  double v_max = 0.0;
};

Vec2 Perp(const Vec2& u) { return {-u.y(), u.x()}; }

// Rotating calipers over a counter-clockwise hull of >= 3 vertices: for each edge i, the
// vertices of largest projection on the edge (a), farthest from it (b) and of smallest
// projection on it (c) only move forward as the edge turns, so all edges take O(h) in total.
Rectangle MinAreaRectangle(const std::vector<Vec2>& hull) {
  const std::size_t h = hull.size();
  auto next = [h](std::size_t i) { return i + 1 == h ? 0 : i + 1; };
  Rectangle best;
  double best_area = std::numeric_limits<double>::infinity();
  std::size_t a = 1;
  std::size_t b = 1;
  std::size_t c = 1;
  for (std::size_t i = 0; i < h; ++i) {
    const Vec2 u = (hull[next(i)] - hull[i]).normalized();
    const Vec2 v = Perp(u);
    // Each climb is bounded by h steps: projections on a convex polygon are unimodal.
    auto climb = [&](std::size_t start, auto value) {
      std::size_t j = start;
      for (std::size_t steps = 0; steps < h && value(hull[next(j)]) > value(hull[j]); ++steps) {
        j = next(j);
      }
      return j;
    };
    if (i == 0) a = next(i);
    a = climb(a, [&](const Vec2& p) { return u.dot(p); });
    if (i == 0) b = a;
    b = climb(b, [&](const Vec2& p) { return v.dot(p); });
    if (i == 0) c = b;
    c = climb(c, [&](const Vec2& p) { return -u.dot(p); });
    Rectangle r{u, u.dot(hull[c]), u.dot(hull[a]), v.dot(hull[i]), v.dot(hull[b])};
    const double area = (r.u_max - r.u_min) * (r.v_max - r.v_min);
    if (area < best_area) {
      best_area = area;
      best = r;
    }
  }
  return best;
}

Rectangle SegmentRectangle(const Vec2& p, const Vec2& q) {
  const Vec2 u = (q - p).normalized();
  return {u, u.dot(p), u.dot(q), Perp(u).dot(p), Perp(u).dot(p)};
}

}  // namespace

OrientedBox FitOrientedBox(const std::vector<Point3f>& points) {
  if (points.empty()) throw std::invalid_argument("FitOrientedBox: no points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double z_min = std::numeric_limits<double>::infinity();
  double z_max = -std::numeric_limits<double>::infinity();
  for (const Point3f& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("FitOrientedBox: a point is not finite");
    mean += p.cast<double>();
    z_min = std::min(z_min, static_cast<double>(p.z()));
    z_max = std::max(z_max, static_cast<double>(p.z()));
  }
  mean /= static_cast<double>(points.size());
  std::vector<Vec2> flat(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    flat[i] = points[i].head<2>().cast<double>() - mean.head<2>();
  }
  const std::vector<Vec2> hull = ConvexHull(flat);
  Rectangle r;  // one distinct point: u = +x, extents 0 about it
  if (hull.size() == 1) {
    r = {Vec2::UnitX(), hull[0].x(), hull[0].x(), hull[0].y(), hull[0].y()};
  } else if (hull.size() == 2) {
    r = SegmentRectangle(hull[0], hull[1]);
  } else {
    r = MinAreaRectangle(hull);
  }
  const Vec2 v = Perp(r.u);
  const Vec2 center =
      mean.head<2>() + r.u * (0.5 * (r.u_min + r.u_max)) + v * (0.5 * (r.v_min + r.v_max));
  double length = r.u_max - r.u_min;
  double width = r.v_max - r.v_min;
  Vec2 axis = r.u;
  if (width > length) {
    std::swap(length, width);
    axis = v;
  }
  double yaw = std::atan2(axis.y(), axis.x());
  if (yaw >= std::numbers::pi / 2) yaw -= std::numbers::pi;
  if (yaw < -std::numbers::pi / 2) yaw += std::numbers::pi;
  OrientedBox box;
  box.center_m = Point3f(static_cast<float>(center.x()), static_cast<float>(center.y()),
                         static_cast<float>(0.5 * (z_min + z_max)));
  box.size_m = Point3f(static_cast<float>(length), static_cast<float>(width),
                       static_cast<float>(z_max - z_min));
  box.yaw_rad = static_cast<float>(yaw);
  return box;
}

}  // namespace lidarclust
