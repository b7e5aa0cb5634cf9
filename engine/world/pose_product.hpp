// The product of two poses spelled out, for the loops that run it at every motion sample
// (forward kinematics, attached objects, the collision parts' world poses): GCC keeps Eigen's
// Transform product out of line there. Bit for bit what `a * b` gives (test
// Kinematics.PoseProductIsEigensBitForBit): Eigen computes linear() = a.linear() * b.linear()
// and translation() = a.linear() * b.translation() + a.translation() with SSE2 packets for
// rows 0 and 1 (each column's three terms summed left to right) and its scalar reduction for
// row 2 (right to left); so does this.
#pragma once

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "world/world.hpp"

namespace asymov::world {

[[gnu::always_inline]] inline Pose pose_product(const Pose& a, const Pose& b) {
#ifdef __SSE2__
  const double* x = a.matrix().data();  // column-major 4 x 4
  const double* y = b.matrix().data();
  Pose r;
  double* z = r.matrix().data();
  const __m128d c0 = _mm_loadu_pd(x), c1 = _mm_loadu_pd(x + 4), c2 = _mm_loadu_pd(x + 8);
  for (int j = 0; j < 4; ++j) {
    const double* yj = y + 4 * j;
    __m128d top = _mm_add_pd(
        _mm_add_pd(_mm_mul_pd(c0, _mm_set1_pd(yj[0])), _mm_mul_pd(c1, _mm_set1_pd(yj[1]))),
        _mm_mul_pd(c2, _mm_set1_pd(yj[2])));
    double bottom = x[2] * yj[0] + (x[6] * yj[1] + x[10] * yj[2]);
    if (j == 3) {  // the translation
      top = _mm_add_pd(top, _mm_loadu_pd(x + 12));
      bottom = bottom + x[14];
    }
    _mm_storeu_pd(z + 4 * j, top);
    z[4 * j + 2] = bottom;
    z[4 * j + 3] = j == 3 ? 1.0 : 0.0;
  }
  return r;
#else
  return a * b;
#endif
}

}  // namespace asymov::world
