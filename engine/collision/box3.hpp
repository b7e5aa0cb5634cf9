// The axis-aligned boxes of collision.cpp's broad phase and box advancement (every moving
// part's world box at every motion sample). Internal to the collision module; a header of its
// own so that test_collision.cpp can hold distance() to the Eigen expression it spells out.
#pragma once

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace asymov::collision::detail {

struct Box3 {
  Eigen::Vector3d lo, hi;
  bool overlaps(const Box3& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
  /// The boxes' gap, 0 when they touch or overlap:
  ///   (o.lo - hi).cwiseMax(lo - o.hi).cwiseMax(Eigen::Vector3d::Zero()).norm()
  /// spelled out in SSE2 as Eigen evaluates it (x and y in one packet, z alone, the squares
  /// summed (x + y) + z), bit for bit (test CollisionBoxes.GapIsEigensNormBitForBit): GCC
  /// left Eigen's assignment loop out of line in the hottest loops. (Zeros' signs may differ
  /// from Eigen's max; their squares do not.)
  /// Finite boxes.
  [[gnu::always_inline]] double distance(const Box3& o) const {
#ifdef __SSE2__
    const __m128d g =
        _mm_max_pd(_mm_max_pd(_mm_sub_pd(_mm_loadu_pd(o.lo.data()), _mm_loadu_pd(hi.data())),
                              _mm_sub_pd(_mm_loadu_pd(lo.data()), _mm_loadu_pd(o.hi.data()))),
                   _mm_setzero_pd());
    const double z = std::max(std::max(o.lo.z() - hi.z(), lo.z() - o.hi.z()), 0.0);
    const __m128d sq = _mm_mul_pd(g, g);
    return std::sqrt((_mm_cvtsd_f64(sq) + _mm_cvtsd_f64(_mm_unpackhi_pd(sq, sq))) + z * z);
#else
    const double x = std::max(std::max(o.lo.x() - hi.x(), lo.x() - o.hi.x()), 0.0);
    const double y = std::max(std::max(o.lo.y() - hi.y(), lo.y() - o.hi.y()), 0.0);
    const double z = std::max(std::max(o.lo.z() - hi.z(), lo.z() - o.hi.z()), 0.0);
    return std::sqrt(x * x + y * y + z * z);
#endif
  }
};

}  // namespace asymov::collision::detail
