// Eigen-decomposition of a small fixed-size symmetric matrix by the cyclic Jacobi method.
//
// liex needs eigenvalues and eigenvectors of 3×3 (plane fits, point spreads), 4×4 (the quaternion
// of a rotation fit) and 6×6 (the Brownian motion's covariance) symmetric matrices. Jacobi rotations
// are accurate to working precision for these sizes (also for repeated or tiny eigenvalues) and are
// a few dozen lines, whereas Eigen's general SelfAdjointEigenSolver brings in its tridiagonalisation
// and blocked Householder kernels, which cost every program that includes it many seconds of
// compile time. Computed in at least double precision; NaN input gives NaN output.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

namespace liex {

template <class S, int N>
struct SymmetricEigen {
  Eigen::Matrix<S, N, 1> values;   ///< ascending
  Eigen::Matrix<S, N, N> vectors;  ///< column k: the unit eigenvector of values(k)
};

/// A = V diag(λ) Vᵀ for a symmetric A (only its upper triangle is read), λ ascending, V orthogonal.
template <class S, int N>
SymmetricEigen<S, N> symmetric_eigen(const Eigen::Matrix<S, N, N>& a_in) {
  static_assert(N > 0, "symmetric_eigen: fixed sizes only");
  using W = std::conditional_t<(sizeof(S) < sizeof(double)), double, S>;
  using Mat = Eigen::Matrix<W, N, N>;
  Mat a;
  for (int i = 0; i < N; ++i)
    for (int j = i; j < N; ++j) a(i, j) = a(j, i) = static_cast<W>(a_in(i, j));
  Mat v = Mat::Identity();
  const W eps = std::numeric_limits<W>::epsilon();
  if (a.allFinite()) {
    for (int sweep = 0; sweep < 64; ++sweep) {
      W off = W(0), diag = W(0);
      for (int i = 0; i < N; ++i) {
        diag += a(i, i) * a(i, i);
        for (int j = i + 1; j < N; ++j) off += a(i, j) * a(i, j);
      }
      if (!(off > W(0.25) * eps * eps * diag)) break;  // what is left off the diagonal is rounding
      for (int p = 0; p < N - 1; ++p) {
        for (int q = p + 1; q < N; ++q) {
          const W apq = a(p, q);
          if (apq == W(0)) continue;
          // The rotation in the (p, q) plane that zeroes a(p, q): t = tan φ, the smaller root of
          // t² + 2θt − 1 = 0 with θ = cot 2φ = (a_qq − a_pp) / (2 a_pq).
          const W theta = (a(q, q) - a(p, p)) / (W(2) * apq);
          const W t = std::abs(theta) > W(1e150)
                          ? W(1) / (W(2) * theta)
                          : (theta >= W(0) ? W(1) : W(-1)) / (std::abs(theta) + std::sqrt(theta * theta + W(1)));
          const W c = W(1) / std::sqrt(t * t + W(1)), s = t * c;
          for (int k = 0; k < N; ++k) {  // A ← A J
            const W akp = a(k, p), akq = a(k, q);
            a(k, p) = c * akp - s * akq;
            a(k, q) = s * akp + c * akq;
          }
          for (int k = 0; k < N; ++k) {  // A ← Jᵀ A
            const W apk = a(p, k), aqk = a(q, k);
            a(p, k) = c * apk - s * aqk;
            a(q, k) = s * apk + c * aqk;
          }
          a(p, q) = a(q, p) = W(0);
          for (int k = 0; k < N; ++k) {  // V ← V J
            const W vkp = v(k, p), vkq = v(k, q);
            v(k, p) = c * vkp - s * vkq;
            v(k, q) = s * vkp + c * vkq;
          }
        }
      }
    }
  } else {
    a.setConstant(std::numeric_limits<W>::quiet_NaN());
    v.setConstant(std::numeric_limits<W>::quiet_NaN());
  }
  // Ascending order (insertion sort of the diagonal, columns of V along).
  Eigen::Matrix<W, N, 1> lambda = a.diagonal();
  for (int i = 1; i < N; ++i)
    for (int k = i; k > 0 && lambda(k) < lambda(k - 1); --k) {
      std::swap(lambda(k), lambda(k - 1));
      v.col(k).swap(v.col(k - 1));
    }
  return {lambda.template cast<S>(), v.template cast<S>()};
}

}  // namespace liex
