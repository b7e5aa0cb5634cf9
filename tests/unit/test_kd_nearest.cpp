// KdNearest (engine/roadmap/kd_nearest.hpp) against a linear scan, under the roadmap's swept
// metric on a free base with a joint (translation + lever × rotation angle + lever × joint): the
// exact search returns the same ids in the same order for every k (ties by id, duplicates
// included); the approximate one returns neighbours within (1 + epsilon) of the true ones,
// rank by rank. The roadmap embeds a free base the same way (Roadmap::Impl::embed).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "roadmap/kd_nearest.hpp"

namespace asymov::roadmap {
namespace {

struct Pt {
  Eigen::Vector3d p;
  Eigen::Quaterniond r;
  double j;
};

constexpr double kLever = 3.5, kJointLever = 0.7;

double metric(const Pt& a, const Pt& b) {
  return (a.p - b.p).norm() + kLever * a.r.angularDistance(b.r) + kJointLever * std::abs(a.j - b.j);
}

std::vector<double> embed(const Pt& x, bool flip) {
  Eigen::Vector4d u = x.r.coeffs();
  if (flip) u = -u;
  return {x.p.x(),           x.p.y(),           x.p.z(),           2 * kLever * u[0],
          2 * kLever * u[1], 2 * kLever * u[2], 2 * kLever * u[3], kJointLever * x.j};
}

std::vector<Pt> points(std::mt19937& g, int n) {
  std::uniform_real_distribution<double> pos(-2, 2), unit(-1, 1);
  std::vector<Pt> out;
  for (int i = 0; i < n; ++i) {
    Eigen::Quaterniond r(unit(g), unit(g), unit(g), unit(g));
    r.normalize();
    out.push_back({{pos(g), pos(g), pos(g)}, r, unit(g)});
    if (i % 17 == 5) out.push_back(out.back());  // exact duplicates: ties broken by id
  }
  return out;
}

KdNearest tree_of(const std::vector<Pt>& pts) {
  KdNearest kd({0, 0, 0, 1, 1, 1, 1, 2}, 6);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Pt& x = pts[i];
    kd.add(static_cast<int>(i), embed(x, x.r.w() < 0).data());
  }
  return kd;
}

std::vector<std::pair<double, int>> scan(const std::vector<Pt>& pts, const Pt& q) {
  std::vector<std::pair<double, int>> all;
  for (std::size_t i = 0; i < pts.size(); ++i)
    all.emplace_back(metric(q, pts[i]), static_cast<int>(i));
  std::sort(all.begin(), all.end());
  return all;
}

TEST(KdNearest, ExactSearchEqualsALinearScan) {
  std::mt19937 g(7);
  const std::vector<Pt> pts = points(g, 1500);
  KdNearest kd = tree_of(pts);
  ASSERT_EQ(kd.size(), static_cast<int>(pts.size()));
  const std::vector<Pt> queries = points(g, 60);
  std::vector<Pt> all_queries = queries;
  all_queries.insert(all_queries.end(), pts.begin(), pts.begin() + 20);  // queries on points
  std::vector<int> got;
  for (const Pt& q : all_queries) {
    const std::vector<double> f = embed(q, false), fl = embed(q, true);
    const auto want = scan(pts, q);
    for (std::size_t k : {1u, 5u, 30u, 200u}) {
      kd.nearest_k(
          {f.data(), fl.data()}, k, [&](int id) { return metric(q, pts[id]); }, got);
      ASSERT_EQ(got.size(), k);
      for (std::size_t i = 0; i < k; ++i) ASSERT_EQ(got[i], want[i].second) << "k " << k;
    }
  }
}

TEST(KdNearest, ApproximateSearchStaysWithinItsFactor) {
  std::mt19937 g(11);
  const std::vector<Pt> pts = points(g, 1500);
  KdNearest kd = tree_of(pts);
  kd.set_epsilon(1.0);
  std::vector<int> got;
  for (const Pt& q : points(g, 60)) {
    const std::vector<double> f = embed(q, false), fl = embed(q, true);
    const auto want = scan(pts, q);
    kd.nearest_k(
        {f.data(), fl.data()}, 20, [&](int id) { return metric(q, pts[id]); }, got);
    ASSERT_EQ(got.size(), 20u);
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_LE(metric(q, pts[got[i]]), 2.0 * want[i].first + 1e-12);
      if (i > 0) {
        EXPECT_LE(metric(q, pts[got[i - 1]]), metric(q, pts[got[i]]));
      }
    }
  }
}

TEST(KdNearest, FewerPointsThanAskedAndEmpty) {
  KdNearest kd({0, 0});
  std::vector<int> got;
  const double q[2] = {0, 0};
  auto exact = [&](int) { return 0.0; };
  kd.nearest_k({q}, 3, exact, got);
  EXPECT_TRUE(got.empty());
  const double a[2] = {1, 0}, b[2] = {0, 2};
  kd.add(0, a);
  kd.add(3, b);  // ids need not be consecutive (the roadmap's leaves are not indexed)
  kd.nearest_k(
      {q}, 3, [&](int id) { return id == 0 ? 1.0 : 2.0; }, got);
  EXPECT_EQ(got, (std::vector<int>{0, 3}));
}

}  // namespace
}  // namespace asymov::roadmap
